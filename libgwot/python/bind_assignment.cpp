// Bindings of gwot::linear_sum_assignment and gwot::hungarian (assignment.hpp).
#include "bind_common.hpp"

#include "gwot/assignment.hpp"

namespace gwot_py {
namespace {

py::dict assignment_to_dict(gwot::AssignmentResult&& r) {
  py::dict d = result_dict(r);
  d["cost"] = r.cost;
  // scipy's (row_ind, col_ind): matched pairs, rows increasing.
  const auto pairs = r.pairs();
  gwot::Indices rows(static_cast<gwot::Index>(pairs.size()));
  gwot::Indices cols(static_cast<gwot::Index>(pairs.size()));
  for (std::size_t k = 0; k < pairs.size(); ++k) {
    rows[static_cast<gwot::Index>(k)] = pairs[k].first;
    cols[static_cast<gwot::Index>(k)] = pairs[k].second;
  }
  d["row_ind"] = to_numpy(std::move(rows));
  d["col_ind"] = to_numpy(std::move(cols));
  d["row_to_col"] = to_numpy(std::move(r.row_to_col));
  d["col_to_row"] = to_numpy(std::move(r.col_to_row));
  d["u"] = to_numpy(std::move(r.u));
  d["v"] = to_numpy(std::move(r.v));
  return d;
}

template <class S>
void bind_assignment_t(py::module_& m) {
  m.def(
      name<S>("linear_sum_assignment").c_str(),
      [](DenseRef<S> cost, bool maximize, gwot::AssignmentAlgorithm algorithm) {
        gwot::AssignmentOptions opt;
        opt.maximize = maximize;
        opt.algorithm = algorithm;
        return assignment_to_dict(without_gil([&] { return gwot::linear_sum_assignment(cost, opt); }));
      },
      py::arg("cost").noconvert(), py::arg("maximize"), py::arg("algorithm"),
      "gwot::linear_sum_assignment; returns a dict (status, row_ind, col_ind, cost, u, v, ...)");
}

}  // namespace

void bind_assignment(py::module_& m) {
  py::enum_<gwot::AssignmentAlgorithm>(m, "AssignmentAlgorithm")
      .value("Auto", gwot::AssignmentAlgorithm::Auto)
      .value("JonkerVolgenant", gwot::AssignmentAlgorithm::JonkerVolgenant)
      .value("ShortestAugmentingPath", gwot::AssignmentAlgorithm::ShortestAugmentingPath)
      .value("Hungarian", gwot::AssignmentAlgorithm::Hungarian);
  bind_assignment_t<double>(m);
  bind_assignment_t<float>(m);
}

}  // namespace gwot_py
