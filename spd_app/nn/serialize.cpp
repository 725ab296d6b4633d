#include <stdexcept>
#include <utility>
#include <vector>

#include "nn/binary_io.hpp"
#include "nn/optim.hpp"

namespace spd::nn {

namespace {
constexpr char kParamMagic[9] = "SPDPARAM";
constexpr std::uint32_t kParamVersion = 1;

void check_not_null(const ParameterList& params, const char* where) {
  for (const Parameter* p : params)
    if (p == nullptr) throw std::invalid_argument(std::string(where) + ": null parameter");
}
}  // namespace

void save_parameters(std::ostream& out, const ParameterList& params) {
  check_not_null(params, "save_parameters");
  detail::BinaryWriter w(out);
  w.header(kParamMagic, kParamVersion);
  w.number<std::uint64_t>(params.size());
  for (const Parameter* p : params) {
    w.string(p->name);
    w.shape(p->value);
    w.data(p->value);
  }
  w.finish("save_parameters");
}

void load_parameters(std::istream& in, const ParameterList& params) {
  check_not_null(params, "load_parameters");
  detail::BinaryReader r(in, "load_parameters");
  r.header(kParamMagic, "a parameter file", kParamVersion);
  // Everything is read and checked before anything is assigned: a failed load leaves the
  // model as it was.
  const std::vector<Matrix> values =
      std::move(detail::read_parameter_table(r, params, 1, {"stream", "model", "the values of"})[0]);
  for (std::size_t i = 0; i < params.size(); ++i) params[i]->value = values[i];  // same size: the storage stays put
}

void copy_parameters(const ParameterList& src, const ParameterList& dst) {
  check_not_null(src, "copy_parameters");
  check_not_null(dst, "copy_parameters");
  if (src.size() != dst.size())
    throw std::invalid_argument("copy_parameters: " + std::to_string(src.size()) +
                                " source and " + std::to_string(dst.size()) +
                                " destination parameters");
  for (std::size_t i = 0; i < src.size(); ++i) {
    const Matrix& a = src[i]->value;
    const Matrix& b = dst[i]->value;
    if (a.rows() != b.rows() || a.cols() != b.cols())
      throw std::invalid_argument("copy_parameters: '" + src[i]->name + "' is " +
                                  std::to_string(a.rows()) + "x" + std::to_string(a.cols()) +
                                  " but '" + dst[i]->name + "' is " + std::to_string(b.rows()) +
                                  "x" + std::to_string(b.cols()));
  }
  for (std::size_t i = 0; i < src.size(); ++i) dst[i]->value = src[i]->value;
}

}  // namespace spd::nn
