// Bindings of gwot::pairwise_distances (distance.hpp) and the 1-D exact OT of emd_1d.hpp.
#include "bind_common.hpp"

#include <string>

#include "gwot/distance.hpp"
#include "gwot/emd_1d.hpp"

namespace gwot_py {
namespace {

template <class S>
void bind_distance_t(py::module_& m) {
  m.def(
      name<S>("dist").c_str(),
      [](DenseRef<S> X1, DenseRef<S> X2, const std::string& metric, double p, VecRef<double> w) {
        gwot::DistanceOptions o;
        o.metric = gwot::metric_from_string(metric);
        o.p = p;
        o.w = w;
        return to_numpy(without_gil([&] { return gwot::pairwise_distances(X1, X2, o); }));
      },
      py::arg("X1").noconvert(), py::arg("X2").noconvert(), py::arg("metric"), py::arg("p"),
      py::arg("w"), "gwot::pairwise_distances");

  m.def(
      name<S>("emd_1d").c_str(),
      [](VecRef<S> x_a, VecRef<S> x_b, VecRef<S> a, VecRef<S> b, const std::string& metric, double p,
         bool dense, double mass_tol) {
        gwot::Emd1dOptions o;
        o.metric = gwot::metric_from_string(metric);
        o.p = p;
        o.dense_plan = dense;
        o.mass_tol = mass_tol;
        auto r = without_gil([&] { return gwot::emd_1d(x_a, x_b, a, b, o); });
        const auto k = static_cast<py::ssize_t>(r.flow.size());
        py::array_t<gwot::Index> rows(k), cols(k);
        py::array_t<S> mass(k);
        gwot::Index* ri = rows.mutable_data();
        gwot::Index* ci = cols.mutable_data();
        S* mi = mass.mutable_data();
        for (const auto& f : r.flow) *ri++ = f.i, *ci++ = f.j, *mi++ = f.mass;
        py::dict d = result_dict(r);
        d["cost"] = r.cost;
        d["plan"] = to_numpy(std::move(r.plan));
        d["rows"] = rows;
        d["cols"] = cols;
        d["mass"] = mass;
        return d;
      },
      py::arg("x_a").noconvert(), py::arg("x_b").noconvert(), py::arg("a").noconvert(),
      py::arg("b").noconvert(), py::arg("metric"), py::arg("p"), py::arg("dense"), py::arg("mass_tol"),
      "gwot::emd_1d; returns a dict (plan, rows, cols, mass, cost, status, message)");

  m.def(
      name<S>("emd2_1d").c_str(),
      [](VecRef<S> x_a, VecRef<S> x_b, VecRef<S> a, VecRef<S> b, const std::string& metric, double p,
         double mass_tol) {
        gwot::Emd1dOptions o;
        o.metric = gwot::metric_from_string(metric);
        o.p = p;
        o.mass_tol = mass_tol;
        return without_gil([&] { return gwot::emd2_1d(x_a, x_b, a, b, o); });
      },
      py::arg("x_a").noconvert(), py::arg("x_b").noconvert(), py::arg("a").noconvert(),
      py::arg("b").noconvert(), py::arg("metric"), py::arg("p"), py::arg("mass_tol"),
      "gwot::emd2_1d (the cost alone)");

  m.def(
      name<S>("wasserstein_1d").c_str(),
      [](VecRef<S> u, VecRef<S> v, VecRef<S> uw, VecRef<S> vw, double p, bool require_sort, double mass_tol) {
        return without_gil([&] { return gwot::wasserstein_1d(u, v, uw, vw, p, require_sort, mass_tol); });
      },
      py::arg("u_values").noconvert(), py::arg("v_values").noconvert(), py::arg("u_weights").noconvert(),
      py::arg("v_weights").noconvert(), py::arg("p"), py::arg("require_sort"), py::arg("mass_tol"),
      "gwot::wasserstein_1d (W_p^p)");
}

}  // namespace

void bind_distance(py::module_& m) {
  bind_distance_t<double>(m);
  bind_distance_t<float>(m);
}

}  // namespace gwot_py
