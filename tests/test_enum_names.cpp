// Every public enum of the library has to_string: each value a distinct lower-case word (the
// spelling the Python module and spd_app's configuration use), "unknown" outside the enum.
#include <doctest/doctest.h>

#include <set>
#include <string>
#include <string_view>
#include <vector>

#include "gwot/gwot.hpp"

namespace {

template <class E>
void check_names(const std::vector<std::pair<E, std::string_view>>& expected) {
  std::set<std::string_view> seen;
  for (const auto& entry : expected) {
    const E value = entry.first;
    const std::string_view name = entry.second;  // not a structured binding: CAPTURE is a lambda (clang 14)
    CAPTURE(name);
    CHECK(gwot::to_string(value) == name);
    CHECK(seen.insert(name).second);
  }
  CHECK(gwot::to_string(static_cast<E>(97)) == "unknown");
}

}  // namespace

TEST_CASE("to_string names every value of every public enum") {
  using namespace gwot;
  check_names<AssignmentAlgorithm>({{AssignmentAlgorithm::Auto, "auto"},
                                    {AssignmentAlgorithm::JonkerVolgenant, "jonker_volgenant"},
                                    {AssignmentAlgorithm::ShortestAugmentingPath, "shortest_augmenting_path"},
                                    {AssignmentAlgorithm::Hungarian, "hungarian"}});
  check_names<BatchedSolver>({{BatchedSolver::Proximal, "proximal"}, {BatchedSolver::Entropic, "entropic"}});
  check_names<BatchedStopping>({{BatchedStopping::PerProblem, "per_problem"}, {BatchedStopping::BatchWide, "batch_wide"}});
  check_names<BatchedNumerics>({{BatchedNumerics::Safe, "safe"}, {BatchedNumerics::Reference, "reference"}});
  check_names<GraphSetValue>({{GraphSetValue::Squared, "squared"}, {GraphSetValue::Root, "root"}});
  check_names<SinkhornMethod>({{SinkhornMethod::Auto, "auto"},
                               {SinkhornMethod::Kernel, "kernel"},
                               {SinkhornMethod::Log, "log"},
                               {SinkhornMethod::EpsilonScaling, "epsilon_scaling"}});
  check_names<MarginalNorm>({{MarginalNorm::L1, "l1"}, {MarginalNorm::L2, "l2"}, {MarginalNorm::Linf, "linf"}});
  check_names<Symmetry>({{Symmetry::Auto, "auto"}, {Symmetry::Symmetric, "symmetric"}, {Symmetry::Asymmetric, "asymmetric"}});
  check_names<MatrixMarketField>(
      {{MatrixMarketField::Real, "real"}, {MatrixMarketField::Integer, "integer"}, {MatrixMarketField::Pattern, "pattern"}});
  check_names<NodeWeighting>({{NodeWeighting::Uniform, "uniform"}, {NodeWeighting::Degree, "degree"}});
  check_names<MatchingRounding>({{MatchingRounding::Assignment, "assignment"}, {MatchingRounding::Greedy, "greedy"}});
  check_names<MatchingPrecision>({{MatchingPrecision::Double, "double"}, {MatchingPrecision::Float, "float"}});
  check_names<GraphMatchingScheme>({{GraphMatchingScheme::Auto, "auto"},
                                    {GraphMatchingScheme::Dense, "dense"},
                                    {GraphMatchingScheme::Anchors, "anchors"}});
  // Older names keep their spelling: the loss and the entropic solver as docs and logs print them.
  CHECK(to_string(GWLoss::Square) == "square");
  CHECK(to_string(GWLoss::KL) == "kl");
  CHECK(to_string(EntropicSolver::PGD) == "PGD");
  CHECK(to_string(EntropicSolver::PPA) == "PPA");
  CHECK(to_string(Status::Converged) == "converged");
}
