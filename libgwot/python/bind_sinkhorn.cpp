// Bindings of gwot::sinkhorn (sinkhorn.hpp).
#include "bind_common.hpp"

#include "gwot/sinkhorn.hpp"

namespace gwot_py {
namespace {

template <class S>
py::dict sinkhorn_to_dict(gwot::SinkhornResult<S>&& r) {
  py::dict d = result_dict(r);
  d["method"] = py::str(std::string(gwot::to_string(r.method)));
  d["niter"] = r.iterations;
  d["err"] = r.marginal_error;
  d["cost"] = r.transport_cost;
  d["objective"] = r.objective;
  d["plan"] = to_numpy(std::move(r.plan));
  d["log_u"] = to_numpy(std::move(r.log_u));
  d["log_v"] = to_numpy(std::move(r.log_v));
  d["f"] = to_numpy(std::move(r.f));
  d["g"] = to_numpy(std::move(r.g));
  return d;
}

template <class S>
void bind_sinkhorn_t(py::module_& m) {
  m.def(
      name<S>("sinkhorn").c_str(),
      [](VecRef<S> a, VecRef<S> b, DenseRef<S> M, double reg, gwot::SinkhornMethod method,
         int max_iter, double tol, int check_every, double mass_tol, bool compute_plan,
         VecRef<S> warm_log_u, VecRef<S> warm_log_v) {
        gwot::SinkhornOptions opt;
        opt.method = method;
        opt.max_iter = max_iter;
        opt.tol = tol;
        opt.check_every = check_every;
        opt.mass_tol = mass_tol;
        opt.compute_plan = compute_plan;
        const gwot::SinkhornWarmStart<S> warm{warm_log_u, warm_log_v};
        return sinkhorn_to_dict(without_gil([&] { return gwot::sinkhorn(a, b, M, static_cast<S>(reg), opt, warm); }));
      },
      py::arg("a").noconvert(), py::arg("b").noconvert(), py::arg("M").noconvert(),
      py::arg("reg"), py::arg("method"), py::arg("max_iter"), py::arg("tol"),
      py::arg("check_every"), py::arg("mass_tol"), py::arg("compute_plan"),
      py::arg("warm_log_u").noconvert(), py::arg("warm_log_v").noconvert(),
      "gwot::sinkhorn; returns a dict (plan, log_u, log_v, f, g, status, niter, err, ...)");
}

}  // namespace

void bind_sinkhorn(py::module_& m) {
  py::enum_<gwot::SinkhornMethod>(m, "SinkhornMethod")
      .value("Auto", gwot::SinkhornMethod::Auto)
      .value("Kernel", gwot::SinkhornMethod::Kernel)
      .value("Log", gwot::SinkhornMethod::Log)
      .value("EpsilonScaling", gwot::SinkhornMethod::EpsilonScaling);
  bind_sinkhorn_t<double>(m);
  bind_sinkhorn_t<float>(m);
}

}  // namespace gwot_py
