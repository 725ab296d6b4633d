// Bindings of semi-relaxed Gromov-Wasserstein (semirelaxed_gromov.hpp): the srGW solver with a
// dense or sparse C1 (float64 only, as the C++ library), graph partitioning by srGW, and the
// partition scores (normalised mutual information, modularity). Graphs and sparse C1 are
// float64 CSR (copied by the caster); labels are int64 NumPy arrays.
#include "bind_common.hpp"

#include "gwot/semirelaxed_gromov.hpp"

namespace gwot_py {
namespace {

using Graph = gwot::SparseMatrix<double>;
using SO = gwot::SemiRelaxedGromovOptions;
using PO = gwot::GraphPartitionOptions;

py::dict srgw_to_dict(gwot::SemiRelaxedGromovResult&& r) {
  py::dict d = result_dict(r);
  d["iterations"] = r.iterations;
  d["value"] = r.value;
  d["frank_wolfe_gap"] = r.frank_wolfe_gap;
  d["history"] = py::cast(r.history);
  d["plan"] = to_numpy(std::move(r.plan));
  d["q"] = to_numpy(std::move(r.q));
  return d;
}

// One binding per structure type C of C1 (DenseRef<double> or const Graph&): the options are
// copied (the Python object may change while the GIL is released).
template <class C>
void bind_srgw(py::module_& m, const char* base, const py::arg& c1) {
  m.def(
      name<double>(base).c_str(),
      [](C C1, DenseRef<double> C2, VecRef<double> p, const SO& options, DenseRef<double> G0) {
        const SO opt = options;
        return srgw_to_dict(
            without_gil([&] { return gwot::semirelaxed_gromov_wasserstein(C1, C2, p, opt, G0); }));
      },
      c1, py::arg("C2").noconvert(), py::arg("p").noconvert(), py::arg("options"), py::arg("G0").noconvert(),
      "gwot::semirelaxed_gromov_wasserstein; returns a dict (plan, q, value, iterations, status, ...)");
}

}  // namespace

void bind_semirelaxed(py::module_& m) {
  py::class_<SO>(m, "SemiRelaxedGromovOptions")
      .def(py::init<>())
      .def_readwrite("symmetry", &SO::symmetry)
      .def_readwrite("max_iter", &SO::max_iter)
      .def_readwrite("tol_rel", &SO::tol_rel)
      .def_readwrite("tol_abs", &SO::tol_abs)
      .def_readwrite("record_history", &SO::record_history)
      .def("validate", &SO::validate, "throws gwot.InvalidArgument naming the option");
  py::class_<PO>(m, "GraphPartitionOptions")
      .def(py::init<>())
      .def_readwrite("srgw", &PO::srgw)
      .def_readwrite("restarts", &PO::restarts)
      .def_readwrite("seed", &PO::seed)
      .def_readwrite("symmetrize", &PO::symmetrize)
      .def("validate", &PO::validate, "throws gwot.InvalidArgument naming the option");

  bind_srgw<DenseRef<double>>(m, "semirelaxed_gromov_wasserstein", py::arg("C1").noconvert());
  bind_srgw<const Graph&>(m, "semirelaxed_gromov_wasserstein_sparse", py::arg("C1"));

  m.def(
      "partition_graph",
      [](const Graph& A, gwot::Index K, const PO& options) {
        const PO opt = options;
        gwot::GraphPartition r = without_gil([&] { return gwot::partition_graph(A, K, opt); });
        const int best_iterations = r.best.iterations;
        py::dict d = srgw_to_dict(std::move(r.best));  // the kept start's plan, q, status, message, ...
        d["best_iterations"] = best_iterations;
        d["iterations"] = r.iterations;  // summed over the starts
        d["labels"] = to_index_array(r.labels);
        d["parts"] = r.parts;
        d["value"] = r.value;
        return d;
      },
      py::arg("A"), py::arg("K"), py::arg("options"),
      "gwot::partition_graph; returns a dict (labels, parts, value, iterations, and the kept start's result)");
  m.def(
      "normalized_mutual_information",
      [](const IndexArray& a, const IndexArray& b) {
        return gwot::normalized_mutual_information(to_index_vector(a), to_index_vector(b));
      },
      py::arg("a"), py::arg("b"));
  m.def(
      "modularity", [](const Graph& A, const IndexArray& labels) { return gwot::modularity(A, to_index_vector(labels)); },
      py::arg("A"), py::arg("labels"));
}

}  // namespace gwot_py
