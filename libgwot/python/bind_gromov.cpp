// Bindings of the Gromov-Wasserstein solvers (gromov.hpp): exact CG GW, fused GW, entropic
// PGD / PPA GW (dense and sparse structure matrices), their fused variants, the tensor
// product / loss helpers and the gradients.
#include "bind_common.hpp"

#include "gwot/gromov.hpp"

namespace gwot_py {
namespace {

template <class S>
using Sparse = gwot::SparseMatrix<S>;

template <class S>
py::dict gromov_to_dict(gwot::GromovResult<S>&& r) {
  py::dict d = result_dict(r);
  d["niter"] = r.iterations;
  d["value"] = r.value;
  d["gw_part"] = r.gw_part;
  d["linear_part"] = r.linear_part;
  d["history"] = py::cast(r.history);
  d["err"] = r.final_error;
  d["inner_iterations"] = r.inner_iterations;
  d["plan"] = to_numpy(std::move(r.plan));
  d["u"] = to_numpy(std::move(r.u));
  d["v"] = to_numpy(std::move(r.v));
  return d;
}

// Every solver call below copies the options (the Python object may change while the GIL is
// released), releases the GIL, runs, and converts the result with the GIL held again.
template <class S, class F>
py::dict run_released(F&& solve) {
  return gromov_to_dict(without_gil(std::forward<F>(solve)));
}

// The solvers that take C1, C2 either dense (NumPy, used in place) or sparse (scipy CSR, copied
// by the caster) are bound once per structure type C: names with `tail` ("" or "_sparse"),
// c1 / c2 the C1, C2 arguments (noconvert() only for dense ones).
template <class S, class C>
void bind_structure_solvers(py::module_& m, const char* tail, const py::arg& c1, const py::arg& c2) {
  using GO = gwot::GromovOptions;
  using EO = gwot::EntropicGromovOptions;
  const auto def_name = [&](const char* base) { return name<S>((std::string(base) + tail).c_str()); };
  m.def(
      def_name("gromov_wasserstein").c_str(),
      [](C C1, C C2, VecRef<S> p, VecRef<S> q, const GO& options, DenseRef<S> G0) {
        const GO opt = options;
        return run_released<S>([&] { return gwot::gromov_wasserstein(C1, C2, p, q, opt, G0); });
      },
      c1, c2, py::arg("p").noconvert(), py::arg("q").noconvert(), py::arg("options"), py::arg("G0").noconvert());
  m.def(
      def_name("entropic_gromov_wasserstein").c_str(),
      [](C C1, C C2, VecRef<S> p, VecRef<S> q, double epsilon, const EO& options, DenseRef<S> G0) {
        const EO opt = options;
        return run_released<S>(
            [&] { return gwot::entropic_gromov_wasserstein(C1, C2, p, q, epsilon, opt, G0); });
      },
      c1, c2, py::arg("p").noconvert(), py::arg("q").noconvert(), py::arg("epsilon"), py::arg("options"),
      py::arg("G0").noconvert());
  m.def(
      def_name("entropic_fused_gromov_wasserstein").c_str(),
      [](DenseRef<S> M, C C1, C C2, VecRef<S> p, VecRef<S> q, double epsilon, double alpha, const EO& options,
         DenseRef<S> G0) {
        const EO opt = options;
        return run_released<S>([&] {
          return gwot::entropic_fused_gromov_wasserstein(M, C1, C2, p, q, epsilon, alpha, opt, G0);
        });
      },
      py::arg("M").noconvert(), c1, c2, py::arg("p").noconvert(), py::arg("q").noconvert(), py::arg("epsilon"),
      py::arg("alpha"), py::arg("options"), py::arg("G0").noconvert());
}

template <class S>
void bind_gromov_t(py::module_& m) {
  bind_structure_solvers<S, DenseRef<S>>(m, "", py::arg("C1").noconvert(), py::arg("C2").noconvert());
  bind_structure_solvers<S, const Sparse<S>&>(m, "_sparse", py::arg("C1"), py::arg("C2"));

  // Fused CG GW: dense structure matrices only.
  using GO = gwot::GromovOptions;
  m.def(
      name<S>("fused_gromov_wasserstein").c_str(),
      [](DenseRef<S> M, DenseRef<S> C1, DenseRef<S> C2, VecRef<S> p, VecRef<S> q, double alpha,
         const GO& options, DenseRef<S> G0) {
        const GO opt = options;
        return run_released<S>(
            [&] { return gwot::fused_gromov_wasserstein(M, C1, C2, p, q, alpha, opt, G0); });
      },
      py::arg("M").noconvert(), py::arg("C1").noconvert(), py::arg("C2").noconvert(),
      py::arg("p").noconvert(), py::arg("q").noconvert(), py::arg("alpha"), py::arg("options"),
      py::arg("G0").noconvert());

  // --- helpers and gradients ---
  m.def(
      name<S>("gw_tensor_product").c_str(),
      [](DenseRef<S> C1, DenseRef<S> C2, VecRef<S> p, VecRef<S> q, DenseRef<S> T,
         gwot::GWLoss loss) {
        return to_numpy(without_gil([&] { return gwot::gw_tensor_product(C1, C2, p, q, T, loss); }));
      },
      py::arg("C1").noconvert(), py::arg("C2").noconvert(), py::arg("p").noconvert(),
      py::arg("q").noconvert(), py::arg("T").noconvert(), py::arg("loss"));
  m.def(
      name<S>("gw_loss").c_str(),
      [](DenseRef<S> C1, DenseRef<S> C2, VecRef<S> p, VecRef<S> q, DenseRef<S> T,
         gwot::GWLoss loss) {
        return without_gil([&] { return gwot::gw_loss(C1, C2, p, q, T, loss); });
      },
      py::arg("C1").noconvert(), py::arg("C2").noconvert(), py::arg("p").noconvert(),
      py::arg("q").noconvert(), py::arg("T").noconvert(), py::arg("loss"));
  m.def(
      name<S>("gromov_gradients").c_str(),
      [](DenseRef<S> C1, DenseRef<S> C2, VecRef<S> p, VecRef<S> q, DenseRef<S> T, VecRef<S> u,
         VecRef<S> v, gwot::GWLoss loss) {
        gwot::GromovResult<S> r;  // the gradients read plan, u and v only
        r.plan = T;
        r.u = u;
        r.v = v;
        gwot::GromovGradients<S> g = without_gil([&] { return gwot::gromov_gradients(C1, C2, p, q, r, loss); });
        py::dict d;
        d["C1"] = to_numpy(std::move(g.dC1));
        d["C2"] = to_numpy(std::move(g.dC2));
        d["p"] = to_numpy(std::move(g.dp));
        d["q"] = to_numpy(std::move(g.dq));
        return d;
      },
      py::arg("C1").noconvert(), py::arg("C2").noconvert(), py::arg("p").noconvert(),
      py::arg("q").noconvert(), py::arg("T").noconvert(), py::arg("u").noconvert(),
      py::arg("v").noconvert(), py::arg("loss"));
}

}  // namespace

void bind_gromov(py::module_& m) {
  py::enum_<gwot::GWLoss>(m, "GWLoss")
      .value("Square", gwot::GWLoss::Square)
      .value("KL", gwot::GWLoss::KL);
  py::enum_<gwot::Symmetry>(m, "Symmetry")
      .value("Auto", gwot::Symmetry::Auto)
      .value("Symmetric", gwot::Symmetry::Symmetric)
      .value("Asymmetric", gwot::Symmetry::Asymmetric);
  py::enum_<gwot::EntropicSolver>(m, "EntropicSolver")
      .value("PGD", gwot::EntropicSolver::PGD)
      .value("PPA", gwot::EntropicSolver::PPA);
  py::enum_<gwot::MarginalNorm>(m, "MarginalNorm")
      .value("L1", gwot::MarginalNorm::L1)
      .value("L2", gwot::MarginalNorm::L2)
      .value("Linf", gwot::MarginalNorm::Linf);

  // Option structs, field for field (defaults are the C++ defaults).
  using SO = gwot::SinkhornOptions;
  py::class_<SO>(m, "SinkhornOptions")
      .def(py::init<>())
      .def_readwrite("method", &SO::method)
      .def_readwrite("max_iter", &SO::max_iter)
      .def_readwrite("tol", &SO::tol)
      .def_readwrite("check_every", &SO::check_every)
      .def_readwrite("norm", &SO::norm)
      .def_readwrite("mass_tol", &SO::mass_tol)
      .def_readwrite("kernel_range_limit", &SO::kernel_range_limit)
      .def_readwrite("epsilon_scaling_threshold", &SO::epsilon_scaling_threshold)
      .def_readwrite("epsilon_scaling_start", &SO::epsilon_scaling_start)
      .def_readwrite("epsilon_scaling_factor", &SO::epsilon_scaling_factor)
      .def_readwrite("epsilon_scaling_stage_iter", &SO::epsilon_scaling_stage_iter)
      .def_readwrite("epsilon_scaling_stage_tol", &SO::epsilon_scaling_stage_tol)
      .def_readwrite("num_threads", &SO::num_threads)
      .def_readwrite("parallel_min_entries", &SO::parallel_min_entries)
      .def_readwrite("compute_plan", &SO::compute_plan);
  using EmO = gwot::EmdOptions;
  py::class_<EmO>(m, "EmdOptions")
      .def(py::init<>())
      .def_readwrite("max_iter", &EmO::max_iter)
      .def_readwrite("mass_tol", &EmO::mass_tol)
      .def_readwrite("center_dual", &EmO::center_dual)
      .def_readwrite("dense_plan", &EmO::dense_plan);
  using GO = gwot::GromovOptions;
  py::class_<GO>(m, "GromovOptions")
      .def(py::init<>())
      .def_readwrite("loss", &GO::loss)
      .def_readwrite("symmetry", &GO::symmetry)
      .def_readwrite("max_iter", &GO::max_iter)
      .def_readwrite("tol_rel", &GO::tol_rel)
      .def_readwrite("tol_abs", &GO::tol_abs)
      .def_readwrite("emd", &GO::emd)
      .def_readwrite("warm_start_emd", &GO::warm_start_emd)
      .def_readwrite("mass_tol", &GO::mass_tol)
      .def_readwrite("record_history", &GO::record_history);
  using EO = gwot::EntropicGromovOptions;
  py::class_<EO>(m, "EntropicGromovOptions")
      .def(py::init<>())
      .def_readwrite("loss", &EO::loss)
      .def_readwrite("symmetry", &EO::symmetry)
      .def_readwrite("solver", &EO::solver)
      .def_readwrite("max_iter", &EO::max_iter)
      .def_readwrite("tol", &EO::tol)
      .def_readwrite("check_every", &EO::check_every)
      .def_readwrite("relative_l1_tol", &EO::relative_l1_tol)
      .def_readwrite("sinkhorn", &EO::sinkhorn)
      .def_readwrite("warm_start_duals", &EO::warm_start_duals)
      .def_readwrite("mass_tol", &EO::mass_tol)
      .def_readwrite("record_history", &EO::record_history);

  m.def("gw_distance", &gwot::gw_distance, py::arg("value"),
        "GW distance of Memoli (0.5 sqrt(value)) from a squared-loss discrepancy");
  m.def("epsilon_from_gwl_beta", &gwot::epsilon_from_gwl_beta, py::arg("beta"));

  bind_gromov_t<double>(m);
  bind_gromov_t<float>(m);
}

}  // namespace gwot_py
