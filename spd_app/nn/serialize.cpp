#include <stdexcept>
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
  w.magic(kParamMagic);
  w.number(kParamVersion);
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
  r.magic(kParamMagic, "a parameter file");
  const auto version = r.number<std::uint32_t>("the version");
  if (version != kParamVersion) r.fail("unsupported version " + std::to_string(version));
  const auto count = r.number<std::uint64_t>("the parameter count");
  if (count != params.size())
    r.fail("the stream holds " + std::to_string(count) + " parameters, the model has " +
           std::to_string(params.size()));
  // Everything is read and checked before anything is assigned: a failed load leaves the
  // model as it was.
  std::vector<Matrix> values(params.size());
  for (std::size_t i = 0; i < params.size(); ++i) {
    const Parameter& p = *params[i];
    const std::string name = r.string("the name of parameter " + std::to_string(i));
    if (name != p.name)
      r.fail("parameter " + std::to_string(i) + " is '" + name + "' in the stream but '" + p.name +
             "' in the model");
    r.shape(p.value, name);
    values[i].resize(p.value.rows(), p.value.cols());
    r.data(values[i], "the values of '" + name + "'");
  }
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
