// Bindings of gwot::barycenter (barycenter.hpp).
#include "bind_common.hpp"

#include "gwot/barycenter.hpp"

namespace gwot_py {
namespace {

template <class S>
void bind_barycenter_t(py::module_& m) {
  m.def(
      name<S>("barycenter").c_str(),
      [](DenseRef<S> A, DenseRef<S> M, double reg, VecRef<S> weights, int max_iter, double tol, bool pot_start) {
        gwot::BarycenterOptions o;
        o.max_iter = max_iter;
        o.tol = tol;
        o.pot_start = pot_start;
        auto r = without_gil([&] { return gwot::barycenter(A, M, reg, weights, o); });
        py::dict d = result_dict(r);
        d["niter"] = r.iterations;
        d["error"] = r.error;
        d["barycenter"] = to_numpy(std::move(r.barycenter));
        return d;
      },
      py::arg("A").noconvert(), py::arg("M").noconvert(), py::arg("reg"), py::arg("weights").noconvert(),
      py::arg("max_iter"), py::arg("tol"), py::arg("pot_start"), "gwot::barycenter; returns a dict (barycenter, error, niter, status, message)");
}

}  // namespace

void bind_barycenter(py::module_& m) {
  bind_barycenter_t<double>(m);
  bind_barycenter_t<float>(m);
}

}  // namespace gwot_py
