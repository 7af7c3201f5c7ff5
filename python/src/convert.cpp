// Conversions between the library's values (JSON summaries, Vec3) and Python objects.
#include <string>

#include "bindings.hpp"

namespace cohort::python {

py::object to_python(const Json& value) {
  switch (value.type()) {
    case Json::value_t::null:
      return py::none();
    case Json::value_t::boolean:
      return py::bool_(value.get<bool>());
    case Json::value_t::number_integer:
      return py::int_(value.get<std::int64_t>());
    case Json::value_t::number_unsigned:
      return py::int_(value.get<std::uint64_t>());
    case Json::value_t::number_float:
      return py::float_(value.get<double>());
    case Json::value_t::string:
      return py::str(value.get_ref<const std::string&>());
    case Json::value_t::array: {
      py::list out;
      for (const Json& item : value) out.append(to_python(item));
      return out;
    }
    case Json::value_t::object: {
      py::dict out;
      for (const auto& [key, item] : value.items()) out[py::str(key)] = to_python(item);
      return out;
    }
    default:
      throw std::runtime_error("cohort: a summary value of unexpected type " +
                               std::string(value.type_name()));
  }
}

Vec3 to_vec3(const DoubleArray& a, const char* what) {
  if (a.ndim() != 1 || a.shape(0) != 3) {
    throw py::value_error(std::string(what) + " must have shape (3,)");
  }
  const double* d = a.data();
  return {d[0], d[1], d[2]};
}

std::vector<Vec3> to_vec3s(const py::object& a, const char* what) {
  std::vector<Vec3> out;
  if (a.is_none()) return out;
  const auto arr = DoubleArray::ensure(a);
  if (!arr) throw py::value_error(std::string(what) + " must be a float array of shape (M, 3)");
  if (arr.size() == 0) return out;
  if (arr.ndim() != 2 || arr.shape(1) != 3) {
    throw py::value_error(std::string(what) + " must have shape (M, 3)");
  }
  const auto rows = static_cast<std::size_t>(arr.shape(0));
  out.resize(rows);
  const double* d = arr.data();
  for (std::size_t i = 0; i < rows; ++i) out[i] = {d[3 * i], d[3 * i + 1], d[3 * i + 2]};
  return out;
}

py::array_t<double> from_vec3(const Vec3& v) {
  py::array_t<double> out(3);
  double* d = out.mutable_data();
  d[0] = v.x;
  d[1] = v.y;
  d[2] = v.z;
  return out;
}

py::array_t<double> from_vec3s(std::span<const Vec3> values) {
  py::array_t<double> out({static_cast<py::ssize_t>(values.size()), py::ssize_t{3}});
  double* d = out.mutable_data();
  for (const Vec3& v : values) {
    d[0] = v.x;
    d[1] = v.y;
    d[2] = v.z;
    d += 3;
  }
  return out;
}

}  // namespace cohort::python
