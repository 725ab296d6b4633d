// Bindings of gwot::emd and gwot::EmdSolver (emd.hpp).
#include "bind_common.hpp"

#include <mutex>

#include "gwot/emd.hpp"

namespace gwot_py {
namespace {

template <class S>
py::dict emd_to_dict(gwot::EmdResult<S>&& r) {
  py::dict d = result_dict(r);
  d["niter"] = r.iterations;
  d["cost"] = r.cost;
  d["plan"] = to_numpy(std::move(r.plan));
  d["u"] = to_numpy(std::move(r.u));
  d["v"] = to_numpy(std::move(r.v));
  return d;
}

gwot::EmdOptions emd_options(gwot::Index max_iter, bool center_dual, double mass_tol) {
  gwot::EmdOptions opt;
  opt.max_iter = max_iter;
  opt.center_dual = center_dual;
  opt.mass_tol = mass_tol;
  return opt;
}

/// EmdSolver plus a mutex: solve() runs without the GIL, so two Python threads sharing one
/// solver object are serialised here instead of racing on its basis.
template <class S>
struct LockedEmdSolver {
  LockedEmdSolver(VecRef<S> a, VecRef<S> b, const gwot::EmdOptions& opt) : solver(a, b, opt) {}
  gwot::EmdSolver<S> solver;
  std::mutex mutex;
};

template <class S>
void bind_emd_t(py::module_& m) {
  m.def(
      name<S>("emd").c_str(),
      [](VecRef<S> a, VecRef<S> b, DenseRef<S> M, gwot::Index max_iter, bool center_dual,
         double mass_tol) {
        const gwot::EmdOptions opt = emd_options(max_iter, center_dual, mass_tol);
        return emd_to_dict(without_gil([&] { return gwot::emd(a, b, M, opt); }));
      },
      py::arg("a").noconvert(), py::arg("b").noconvert(), py::arg("M").noconvert(),
      py::arg("max_iter"), py::arg("center_dual"), py::arg("mass_tol"),
      "gwot::emd; returns a dict (plan, u, v, cost, status, niter, message)");

  using Solver = LockedEmdSolver<S>;
  py::class_<Solver>(m, name<S>("EmdSolver").c_str())
      .def(py::init([](VecRef<S> a, VecRef<S> b, gwot::Index max_iter, bool center_dual,
                       double mass_tol) {
             return new Solver(a, b, emd_options(max_iter, center_dual, mass_tol));
           }),
           py::arg("a").noconvert(), py::arg("b").noconvert(), py::arg("max_iter"),
           py::arg("center_dual"), py::arg("mass_tol"))
      .def(
          "solve",
          [](Solver& s, DenseRef<S> M) {
            return emd_to_dict(without_gil([&] {
              std::lock_guard<std::mutex> lock(s.mutex);
              return s.solver.solve(M);
            }));
          },
          py::arg("M").noconvert())
      .def("reset", [](Solver& s) {
        without_gil([&] {
          std::lock_guard<std::mutex> lock(s.mutex);
          s.solver.reset();
        });
      });
}

}  // namespace

void bind_emd(py::module_& m) {
  bind_emd_t<double>(m);
  bind_emd_t<float>(m);
}

}  // namespace gwot_py
