// The pretraining loop (Algorithm 1): round robin over separate skills, t_start, rewarded
// episodes only in the buffers, and a restored pretrainer continuing exactly.
#include <doctest/doctest.h>

#include <sstream>

#include "envs/mpe_tag.hpp"
#include "tiny_qmix.hpp"
#include "url/pretrainer.hpp"

using namespace spd;

namespace {
using test::tiny_qmix;
url::UrlConfig tiny_url(url::Algorithm a) {
  url::UrlConfig u;
  u.algorithm = a;
  u.skills = 3;
  u.t_start = 150;  // three 50-step episodes only fill the caches
  u.disc_batch = 20;
  u.disc_hidden = 16;
  return u;
}
std::unique_ptr<url::Pretrainer> make(url::Algorithm a) {
  return std::make_unique<url::Pretrainer>(envs::make_mpe_tag(envs::spd_tag_preset(), 4), tiny_qmix(),
                                           tiny_url(a), 11);
}
}  // namespace

TEST_CASE("url: pretraining visits skills in turn, rewards only after t_start, trains rewarded episodes") {
  auto p = make(url::Algorithm::Spd);
  for (int k = 0; k < 3; ++k) {
    const url::SkillEpisode e = p->train_episode();
    CHECK(e.skill == k);
    CHECK_FALSE(e.reward.rewarded);  // before t_start: caches only
    CHECK_FALSE(e.inserted);
    CHECK_FALSE(e.trained);
  }
  int trained = 0;
  for (int k = 3; k < 12; ++k) {
    const url::SkillEpisode e = p->train_episode();
    CHECK(e.skill == k % 3);
    CHECK(e.reward.rewarded);  // every other skill holds >= 50 graphs by now
    CHECK(e.inserted);
    CHECK(e.reward.nearest_skill != e.skill);
    CHECK(e.reward.d_sp > 0.0);
    trained += e.trained ? 1 : 0;
  }
  CHECK(trained == 9 - 3);  // a skill trains once its buffer holds batch_size = 2 episodes
  CHECK(p->t_env() == 12 * 50);
  // Greedy tests feed the caches and report (logged) rewards, but do not count as training.
  const auto tests = p->test(2);
  CHECK(tests.size() == 2);
  CHECK(tests[0].reward.rewarded);
  CHECK(p->t_env() == 12 * 50);
}

TEST_CASE("url: a restored pretrainer continues exactly as an uninterrupted one (SPD, DIAYN, WURL)") {
  for (url::Algorithm a : {url::Algorithm::Spd, url::Algorithm::Diayn, url::Algorithm::Wurl}) {
    CAPTURE(static_cast<int>(a));
    auto p = make(a);
    for (int k = 0; k < 7; ++k) p->train_episode();
    std::stringstream mid;
    p->save(mid);
    for (int k = 0; k < 5; ++k) p->train_episode();
    auto q = make(a);
    q->load(mid);
    for (int k = 0; k < 5; ++k) q->train_episode();
    std::stringstream sp, sq;
    p->save(sp);
    q->save(sq);
    CHECK(p->t_env() == q->t_env());
    CHECK(sp.str() == sq.str());
  }
  auto p = make(url::Algorithm::Spd);
  std::stringstream s;
  p->save(s);
  url::UrlConfig other = tiny_url(url::Algorithm::Spd);
  other.skills = 4;
  url::Pretrainer q(envs::make_mpe_tag(envs::spd_tag_preset(), 4), tiny_qmix(), other, 11);
  CHECK_THROWS_WITH_AS(q.load(s), doctest::Contains("skills"), std::runtime_error);
}
