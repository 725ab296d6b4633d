#include "url/unsupervised_reward.hpp"

#include <stdexcept>
#include <string>

#include "url/diayn_reward.hpp"
#include "url/spd_reward.hpp"
#include "url/wurl_reward.hpp"

namespace spd::url {

const UrlConfig& checked_reward_config(const UrlConfig& config, int nodes, Algorithm algorithm, const char* word,
                                       const char* who) {
  if (std::string why; !config.is_valid(&why)) throw std::invalid_argument(std::string(who) + ": " + why);
  if (config.algorithm != algorithm)
    throw std::invalid_argument(std::string(who) + ": url.algorithm is not " + word);
  if (nodes < 1) throw std::invalid_argument(std::string(who) + ": nodes must be >= 1");
  return config;
}

std::unique_ptr<UnsupervisedReward> make_unsupervised_reward(const UrlConfig& config, int nodes) {
  if (std::string why; !config.is_valid(&why))
    throw std::invalid_argument("make_unsupervised_reward: " + why);
  switch (config.algorithm) {
    case Algorithm::Spd: return std::make_unique<SpdReward>(config, nodes);
    case Algorithm::Diayn: return std::make_unique<DiaynDiscriminatorReward>(config, nodes);
    case Algorithm::Wurl: return std::make_unique<WurlReward>(config, nodes);
  }
  throw std::invalid_argument("make_unsupervised_reward: unknown url.algorithm");
}

}  // namespace spd::url
