// Coefficient sets: read, write, edit, convert (length, origin) and compare.
#include <cmath>

#include "bindings.hpp"
#include "manta/coefficients/coefficient_set.hpp"
#include "manta/coefficients/conversions.hpp"

namespace manta::python {

namespace co = manta::coefficients;

void bindSets(py::module_& m) {
  using Set = co::CoefficientSet;
  py::class_<Set>(m, "CoefficientSet",
                  "A coefficient set (prime system with its reference quantities; docs/coefficients.md).")
      .def_static("read", &co::readCoefficientSet, py::arg("path"), "Reads and validates a set file (JSON).")
      .def_static(
          "from_json",
          [](const std::string& text, const std::string& name) { return co::parseCoefficientSet(text, name); },
          py::arg("text"), py::arg("name") = "(string)", "Parses a set from JSON text (`name` appears in errors).")
      .def("to_json", [](const Set& s) { return co::toJson(s); })
      .def(
          "save", [](const Set& s, const std::filesystem::path& p) { co::writeCoefficientSet(s, p); }, py::arg("path"),
          "Writes the set atomically.")
      .def("validate", &Set::validate, "Raises InputError naming the field when the set is unphysical.")
      .def("copy", [](const Set& s) { return Set(s); })
      .def_readwrite("vehicle_name", &Set::vehicleName)
      .def_readwrite("configuration", &Set::configuration)
      .def_readwrite("description", &Set::description)
      .def_property_readonly(
          "reference",
          [](const Set& s) {
            py::dict d;
            d["rho"] = s.reference.rho;
            d["g"] = s.reference.g;
            d["length"] = s.reference.length;
            d["length_name"] = s.reference.lengthName;
            d["origin_aft_of_nose"] = s.reference.originAftOfNose;
            d["speed"] = s.reference.speed;
            d["source"] = s.reference.source;
            return d;
          },
          "rho [kg/m³], g [m/s²], length [m] and its name, origin [m aft of the nose], speed [m/s]")
      .def_property_readonly(
          "mass",
          [](const Set& s) {
            py::dict d;
            d["mass"] = s.mass.mass;
            d["weight"] = s.mass.weight;
            d["buoyancy"] = s.mass.buoyancy;
            d["cg"] = s.mass.cg;
            d["cb"] = s.mass.cb;
            return d;
          },
          "mass [kg], weight and buoyancy [N], CG and CB from the origin [m]")
      .def_property_readonly(
          "coefficients",
          [](const Set& s) {
            py::dict d;
            for (const auto& [k, c] : s.coefficients) d[py::str(k)] = c.value;
            return d;
          },
          "{name: value} of every coefficient (prime)")
      .def(
          "source", [](const Set& s, const std::string& k) { return s.coefficients.at(k).source; }, py::arg("name"))
      .def(
          "stderr",
          [](const Set& s, const std::string& k) -> py::object {
            const auto& c = s.coefficients.at(k);
            return c.stderr_ ? py::object(py::float_(*c.stderr_)) : py::object(py::none());
          },
          py::arg("name"), "standard error of a coefficient, or None")
      .def("__contains__", &Set::has)
      .def("__getitem__",
           [](const Set& s, const std::string& k) {
             if (!s.has(k)) throw py::key_error(k);
             return s.coefficients.at(k).value;
           })
      .def("__setitem__", [](Set& s, const std::string& k, double v) { s.set(k, v, "set from Python"); })
      .def("__len__", [](const Set& s) { return s.coefficients.size(); })
      .def(
          "with_length",
          [](const Set& s, double length, const std::string& name) { return co::withReferenceLength(s, length, name); },
          py::arg("length"), py::arg("name") = "L", "The set on another reference length [m].")
      .def("with_origin", &co::withOrigin, py::arg("origin_aft_of_nose"),
           "The set about another origin [m aft of the nose].")
      .def("on_reference", &co::onReference, py::arg("length"), py::arg("length_name"), py::arg("origin_aft_of_nose"),
           "The set moved to the origin, then to the length.")
      .def(
          "compare",
          [](const Set& a, const Set& reference) {
            // The reference on this set's length and origin first, as `manta compare`.
            const Set b =
                co::onReference(reference, a.reference.length, a.reference.lengthName, a.reference.originAftOfNose);
            py::dict out;
            for (const auto& [key, c] : a.coefficients) {
              if (!b.has(key)) continue;
              const double r = b.coefficients.at(key).value;
              out[py::str(key)] = py::make_tuple(c.value, r, r != 0 ? (c.value - r) / std::abs(r) : NAN);
            }
            return out;
          },
          py::arg("reference"),
          "{name: (value, reference value, (value − reference)/|reference|)} on this set's length and origin.")
      .def("__repr__", [](const Set& s) {
        return "<CoefficientSet '" + s.vehicleName + "', " + std::to_string(s.coefficients.size()) + " coefficients>";
      });
  m.def("read_set", &co::readCoefficientSet, py::arg("path"), "Reads and validates a coefficient set (JSON).");
}

}  // namespace manta::python
