// Bindings of gwot::gromov_barycenters and entropic_gromov_barycenters (gromov_barycenter.hpp).
// The matrices arrive as a list of NumPy arrays and are copied (the caster builds the
// std::vector); the options struct is bound field for field, its gw / entropic members being
// the GromovOptions / EntropicGromovOptions of bind_gromov.cpp.
#include "bind_common.hpp"

#include "gwot/gromov_barycenter.hpp"

namespace gwot_py {
namespace {

template <class S>
py::dict barycenter_to_dict(gwot::GromovBarycenterResult<S>&& r) {
  py::dict d = result_dict(r);
  d["niter"] = r.iterations;
  d["C"] = to_numpy(std::move(r.C));
  py::list plans;
  for (auto& T : r.plans) plans.append(to_numpy(std::move(T)));
  d["T"] = plans;
  d["value"] = r.value;
  d["err"] = py::cast(r.history);
  d["final_error"] = r.final_error;
  d["inner_iterations"] = r.inner_iterations;
  d["inner_not_converged"] = r.inner_not_converged;
  return d;
}

template <class S>
void bind_gromov_barycenter_t(py::module_& m) {
  using O = gwot::GromovBarycenterOptions;
  using Mats = std::vector<gwot::Matrix<S>>;
  using Vecs = std::vector<gwot::Vector<S>>;
  m.def(
      name<S>("gromov_barycenters").c_str(),
      [](gwot::Index N, const Mats& Cs, const Vecs& ps, VecRef<S> p, VecRef<S> lambdas, const O& options,
         DenseRef<S> init_C) {
        const O o = options;
        return barycenter_to_dict(
            without_gil([&] { return gwot::gromov_barycenters(N, Cs, ps, p, lambdas, o, init_C); }));
      },
      py::arg("N"), py::arg("Cs"), py::arg("ps"), py::arg("p").noconvert(), py::arg("lambdas").noconvert(),
      py::arg("options"), py::arg("init_C").noconvert());
  m.def(
      name<S>("entropic_gromov_barycenters").c_str(),
      [](gwot::Index N, const Mats& Cs, const Vecs& ps, VecRef<S> p, VecRef<S> lambdas, double epsilon,
         const O& options, DenseRef<S> init_C) {
        const O o = options;
        return barycenter_to_dict(without_gil(
            [&] { return gwot::entropic_gromov_barycenters(N, Cs, ps, p, lambdas, epsilon, o, init_C); }));
      },
      py::arg("N"), py::arg("Cs"), py::arg("ps"), py::arg("p").noconvert(), py::arg("lambdas").noconvert(),
      py::arg("epsilon"), py::arg("options"), py::arg("init_C").noconvert());
}

}  // namespace

void bind_gromov_barycenter(py::module_& m) {
  using O = gwot::GromovBarycenterOptions;
  py::class_<O>(m, "GromovBarycenterOptions")
      .def(py::init<>())
      .def_readwrite("loss", &O::loss)
      .def_readwrite("max_iter", &O::max_iter)
      .def_readwrite("tol", &O::tol)
      .def_readwrite("check_every", &O::check_every)
      .def_readwrite("gw", &O::gw)
      .def_readwrite("entropic", &O::entropic)
      .def_readwrite("warm_start_plans", &O::warm_start_plans)
      .def_readwrite("pot_kl_update", &O::pot_kl_update)
      .def_readwrite("seed", &O::seed)
      .def_readwrite("record_history", &O::record_history);
  m.def("gromov_barycenter_random_start", &gwot::gromov_barycenter_random_start, py::arg("N"), py::arg("seed"));
  bind_gromov_barycenter_t<double>(m);
  bind_gromov_barycenter_t<float>(m);
}

}  // namespace gwot_py
