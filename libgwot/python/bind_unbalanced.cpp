// Bindings of gwot::sinkhorn_unbalanced (unbalanced.hpp).
#include "bind_common.hpp"

#include "gwot/unbalanced.hpp"

namespace gwot_py {
namespace {

template <class S>
void bind_unbalanced_t(py::module_& m) {
  m.def(
      name<S>("sinkhorn_unbalanced").c_str(),
      [](VecRef<S> a, VecRef<S> b, DenseRef<S> M, double reg, double reg_m, int max_iter, double tol,
         bool compute_plan) {
        gwot::UnbalancedOptions o;
        o.max_iter = max_iter;
        o.tol = tol;
        o.compute_plan = compute_plan;
        auto r = without_gil([&] { return gwot::sinkhorn_unbalanced(a, b, M, reg, reg_m, o); });
        py::dict d = result_dict(r);
        d["niter"] = r.iterations;
        d["error"] = r.error;
        d["cost"] = r.transport_cost;
        d["objective"] = r.objective;
        d["mass"] = r.mass;
        d["plan"] = to_numpy(std::move(r.plan));
        d["logu"] = to_numpy(std::move(r.log_u));
        d["logv"] = to_numpy(std::move(r.log_v));
        return d;
      },
      py::arg("a").noconvert(), py::arg("b").noconvert(), py::arg("M").noconvert(), py::arg("reg"),
      py::arg("reg_m"), py::arg("max_iter"), py::arg("tol"), py::arg("compute_plan"),
      "gwot::sinkhorn_unbalanced; returns a dict (plan, logu, logv, cost, objective, mass, error, "
      "niter, status, message)");
}

}  // namespace

void bind_unbalanced(py::module_& m) {
  bind_unbalanced_t<double>(m);
  bind_unbalanced_t<float>(m);
}

}  // namespace gwot_py
