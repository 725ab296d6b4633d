// UrlConfig::validate and the reward factory.
#include <doctest/doctest.h>

#include <functional>
#include <stdexcept>
#include <string>

#include "temp_dir.hpp"
#include "url/diayn_reward.hpp"
#include "url/spd_reward.hpp"
#include "url/unsupervised_reward.hpp"
#include "url/wurl_reward.hpp"

using namespace spd::url;

namespace {

std::string why(const std::function<void(UrlConfig&)>& edit, Algorithm a = Algorithm::Spd) {
  UrlConfig c;
  c.algorithm = a;
  edit(c);
  return spd::test::problem_of(c);
}

}  // namespace

TEST_CASE("url: the default configuration is valid for every algorithm") {
  for (const auto a : {Algorithm::Spd, Algorithm::Diayn, Algorithm::Wurl}) CHECK(why([](UrlConfig&) {}, a).empty());
}

TEST_CASE("url: validate names the offending key") {
  CHECK(why([](UrlConfig& c) { c.skills = 1; }).find("url.skills") == 0);
  CHECK(why([](UrlConfig& c) { c.target_batch = 0; }).find("url.target_batch") == 0);
  CHECK(why([](UrlConfig& c) { c.max_segment = 51; }).find("url.max_segment") == 0);
  CHECK(why([](UrlConfig& c) { c.max_segment = 51; }, Algorithm::Wurl).empty());  // T > B is SPD's problem only
  CHECK(why([](UrlConfig& c) { c.max_segment = 0; }).find("url.max_segment") == 0);
  CHECK(why([](UrlConfig& c) { c.beta_r = 0; }).find("url.beta_r") == 0);
  CHECK(why([](UrlConfig& c) { c.beta_r = -1; }).find("url.beta_r") == 0);
  CHECK(why([](UrlConfig& c) { c.t_start = -1; }).find("url.t_start") == 0);
  CHECK(why([](UrlConfig& c) { c.cache_size = 10; }).find("url.target_batch") == 0);
  CHECK(why([](UrlConfig& c) { c.cache_size = 0; }).find("url.cache_size") == 0);
  CHECK(why([](UrlConfig& c) { c.gw_beta = 0; }).find("url.gw_beta") == 0);
  CHECK(why([](UrlConfig& c) { c.gw_outer_iterations = 0; }).find("url.gw_outer_iterations") == 0);
  CHECK(why([](UrlConfig& c) { c.gw_inner_iterations = 0; }).find("url.gw_inner_iterations") == 0);
  CHECK(why([](UrlConfig& c) { c.gw_outer_tol = -1e-3; }).find("url.gw_outer_tol") == 0);
  CHECK(why([](UrlConfig& c) { c.gw_inner_tol = -1e-3; }).find("url.gw_inner_tol") == 0);
  CHECK(why([](UrlConfig& c) { c.suboptimal_outer_iterations = -1; }).find("url.suboptimal_outer_iterations") == 0);
  CHECK(why([](UrlConfig& c) { c.sparse_return = true; }, Algorithm::Diayn).find("url.sparse_return") == 0);
  CHECK(why([](UrlConfig& c) { c.no_match = true; }, Algorithm::Wurl).find("url.no_match") == 0);
  CHECK(why([](UrlConfig& c) { c.disc_hidden = 0; }, Algorithm::Diayn).find("url.disc_hidden") == 0);
  CHECK(why([](UrlConfig& c) { c.disc_lr = 0; }, Algorithm::Diayn).find("url.disc_lr") == 0);
  CHECK(why([](UrlConfig& c) { c.disc_batch = 20000; }, Algorithm::Diayn).find("url.disc_batch") == 0);
  CHECK(why([](UrlConfig& c) { c.wurl_projections = 0; }, Algorithm::Wurl).find("url.wurl_projections") == 0);
  CHECK(why([](UrlConfig& c) { c.algorithm = static_cast<Algorithm>(7); }).find("url.algorithm") == 0);
}

TEST_CASE("url: make_unsupervised_reward builds the configured algorithm and rejects bad configs") {
  UrlConfig c;
  CHECK(dynamic_cast<SpdReward*>(make_unsupervised_reward(c, 4).get()) != nullptr);
  c.algorithm = Algorithm::Diayn;
  CHECK(dynamic_cast<DiaynDiscriminatorReward*>(make_unsupervised_reward(c, 4).get()) != nullptr);
  c.algorithm = Algorithm::Wurl;
  CHECK(dynamic_cast<WurlReward*>(make_unsupervised_reward(c, 4).get()) != nullptr);
  c.skills = 1;
  CHECK_THROWS_WITH_AS(make_unsupervised_reward(c, 4), doctest::Contains("url.skills"), std::invalid_argument);
  UrlConfig spd;
  CHECK_THROWS_AS(make_unsupervised_reward(spd, 17), std::invalid_argument);  // beyond the batched GW solver
  CHECK_THROWS_AS(make_unsupervised_reward(spd, 0), std::invalid_argument);
}
