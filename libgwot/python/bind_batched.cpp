// Bindings of the batched small-graph GW solver, the graph-set discrepancy and the d_sp metric
// (batched.hpp, graph_set.hpp).
#include "bind_common.hpp"

#include <pybind11/numpy.h>

#include <optional>
#include <stdexcept>
#include <vector>

#include "gwot/batched.hpp"
#include "gwot/graph_set.hpp"

namespace gwot_py {
namespace {

template <class S>
using Arr = py::array_t<S, py::array::c_style>;

// Options from a dict of Python values (keys as in gwot::BatchedGWOptions).
gwot::BatchedGWOptions batched_options(const py::dict& d) {
  gwot::BatchedGWOptions o;
  for (auto item : d) {
    const std::string k = py::str(item.first);
    const py::handle v = item.second;
    if (k == "solver") {
      const std::string s = py::str(v);
      if (s == "proximal") o.solver = gwot::BatchedSolver::Proximal;
      else if (s == "entropic") o.solver = gwot::BatchedSolver::Entropic;
      else throw py::value_error("solver must be 'proximal' or 'entropic', got '" + s + "'");
    } else if (k == "stopping") {
      const std::string s = py::str(v);
      if (s == "per_problem") o.stopping = gwot::BatchedStopping::PerProblem;
      else if (s == "batch_wide") o.stopping = gwot::BatchedStopping::BatchWide;
      else throw py::value_error("stopping must be 'per_problem' or 'batch_wide', got '" + s + "'");
    } else if (k == "numerics") {
      const std::string s = py::str(v);
      if (s == "safe") o.numerics = gwot::BatchedNumerics::Safe;
      else if (s == "reference") o.numerics = gwot::BatchedNumerics::Reference;
      else throw py::value_error("numerics must be 'safe' or 'reference', got '" + s + "'");
    } else if (k == "beta") o.beta = v.cast<double>();
    else if (k == "outer_iter") o.outer_iter = v.cast<int>();
    else if (k == "inner_iter") o.inner_iter = v.cast<int>();
    else if (k == "outer_tol") o.outer_tol = v.cast<double>();
    else if (k == "inner_tol") o.inner_tol = v.cast<double>();
    else if (k == "exact_value") o.exact_value = v.cast<bool>();
    else if (k == "num_threads") o.num_threads = v.cast<int>();
    else
      throw py::type_error("unknown option '" + k + "' (valid: solver, beta, outer_iter, inner_iter, outer_tol, "
                           "inner_tol, stopping, numerics, exact_value, num_threads)");
  }
  return o;
}

template <class S>
gwot::GraphBatch<S> batch_of(const Arr<S>& a, const char* name) {
  if (a.ndim() != 3 || a.shape(1) != a.shape(2))
    throw py::value_error(std::string(name) + " must have shape (count, n, n)");
  return {a.data(), gwot::Index(a.shape(0)), gwot::Index(a.shape(1))};
}

template <class S>
void bind_batched_t(py::module_& m) {
  m.def(
      name<S>("batched_gw").c_str(),
      [](const Arr<S>& src, const Arr<S>& tgt, py::object pairs, const py::dict& opts) {
        const auto s = batch_of(src, "sources"), t = batch_of(tgt, "targets");
        const auto o = batched_options(opts);
        const bool all = pairs.is_none();
        std::vector<std::pair<gwot::Index, gwot::Index>> pv;
        if (!all) pv = pairs.cast<std::vector<std::pair<gwot::Index, gwot::Index>>>();
        gwot::BatchedGWResult<S> r =
            without_gil([&] { return all ? gwot::batched_gw_all_pairs(s, t, o) : gwot::batched_gw(s, t, pv, o); });
        py::dict d;
        gwot::Vector<S> values = std::move(r.values);
        d["values"] = all ? py::object(to_numpy(gwot::Matrix<S>(Eigen::Map<const gwot::Matrix<S>>(values.data(), s.count, t.count))))
                          : to_numpy(std::move(values));
        d["outer_iterations"] = to_numpy(std::move(r.outer_iterations));
        d["converged"] = r.converged;
        d["log_domain_fallbacks"] = r.log_domain_fallbacks;
        d["flops"] = r.flops;
        d["message"] = r.message;
        return d;
      },
      py::arg("sources"), py::arg("targets"), py::arg("pairs"), py::arg("options"));

  m.def(
      name<S>("graph_set_discrepancy").c_str(),
      [](const Arr<S>& cur, const std::vector<Arr<S>>& others, bool optimal_matching, py::object matching_opts,
         bool sparse_return, const std::string& value, const py::dict& opts) {
        gwot::GraphSetOptions o;
        o.gw = batched_options(opts);
        o.optimal_matching = optimal_matching;
        if (!matching_opts.is_none()) o.matching_gw = batched_options(matching_opts.cast<py::dict>());
        o.sparse_return = sparse_return;
        if (value == "squared") o.value = gwot::GraphSetValue::Squared;
        else if (value == "root") o.value = gwot::GraphSetValue::Root;
        else throw py::value_error("value must be 'squared' or 'root', got '" + value + "'");
        const auto c = batch_of(cur, "current");
        std::vector<gwot::GraphBatch<S>> ob;
        for (const auto& a : others) ob.push_back(batch_of(a, "others[k]"));
        gwot::GraphSetResult<S> r = without_gil([&] { return gwot::graph_set_discrepancy(c, ob, o); });
        py::dict d;
        py::list costs, matching;
        for (auto& x : r.costs) costs.append(to_numpy(std::move(x)));
        for (auto& x : r.matching) matching.append(to_numpy(std::move(x)));
        d["costs"] = costs;
        d["matching"] = matching;
        d["matched_sum"] = to_numpy(std::move(r.matched_sum));
        d["nearest"] = r.nearest;
        d["discrepancy"] = r.discrepancy;
        d["optimal_discrepancy"] = r.optimal_discrepancy;
        d["per_graph"] = to_numpy(std::move(r.per_graph));
        d["problems"] = r.problems;
        d["flops"] = r.flops;
        d["message"] = r.message;
        return d;
      },
      py::arg("current"), py::arg("others"), py::arg("optimal_matching"), py::arg("matching_options"),
      py::arg("sparse_return"), py::arg("value"), py::arg("options"));

  m.def(
      name<S>("dsp_metric").c_str(),
      [](const std::vector<Arr<S>>& sets, gwot::Index subset, int repeats, std::uint64_t seed, const py::dict& opts,
         const std::optional<py::dict>& compare, double collapse_threshold) {
        gwot::DspMetricOptions o;
        o.subset = subset;
        o.repeats = repeats;
        o.seed = seed;
        o.set.gw = batched_options(opts);
        if (compare) o.compare_gw = batched_options(*compare);
        o.collapse_threshold = collapse_threshold;
        std::vector<gwot::GraphBatch<S>> sb;
        for (const auto& a : sets) sb.push_back(batch_of(a, "sets[k]"));
        gwot::DspMetricResult r = without_gil([&] { return gwot::dsp_metric(sb, o); });
        py::dict d;
        d["per_set_mean"] = to_numpy(std::move(r.per_set_mean));
        d["per_set_std"] = to_numpy(std::move(r.per_set_std));
        d["mean"] = r.mean;
        d["subset"] = r.subset;
        d["problems"] = r.problems;
        if (compare) {
          d["compare_per_set_mean"] = to_numpy(std::move(r.compare_per_set_mean));
          d["compare_per_set_std"] = to_numpy(std::move(r.compare_per_set_std));
          d["compare_mean"] = r.compare_mean;
          d["collapsed"] = r.collapsed;
          d["compare_collapsed"] = r.compare_collapsed;
        }
        return d;
      },
      py::arg("sets"), py::arg("subset"), py::arg("repeats"), py::arg("seed"), py::arg("options"), py::arg("compare"),
      py::arg("collapse_threshold"));
}

}  // namespace

void bind_batched(py::module_& m) {
  bind_batched_t<double>(m);
  bind_batched_t<float>(m);
}

}  // namespace gwot_py
