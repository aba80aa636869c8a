// SPDX-License-Identifier: MIT
#include "gics/core/signature/descriptor_io.h"

#include "gics/core/support/array_io.h"
#include "gics/core/support/atomic_file.h"
#include "gics/core/support/error.h"
#include "support/fnv1a.h"
#include "support/regular_file.h"

#include <nlohmann/json.hpp>

#include <cstdio>
#include <cstdlib>

namespace gics {
namespace {

constexpr const char* kFormat = "gics-descriptors";
constexpr int kVersion = 1;

std::string fnv1a(const void* data, size_t bytes) {
  return detail::fnv1a_hex(data, bytes);
}

nlohmann::json options_json(const SignatureOptions& o, Method method) {
  nlohmann::json j = {
      {"samples", o.samples},        {"ls", o.ls},
      {"sampling", o.sampling.name}, {"exponent", o.sampling.function ? 0.0 : o.sampling.exponent},
      {"normalized", o.normalized},  {"method", std::string(to_string(method))}};
  // Only when set, so that the paper's signatures keep their sidecars and cache keys.
  if (o.cone_radius > 0.0) j["cone_radius"] = o.cone_radius;
  return j;
}

}  // namespace

std::filesystem::path sidecar_path(const std::filesystem::path& npy) {
  std::filesystem::path json = npy;
  json.replace_extension(".json");
  return json;
}

void save_descriptors(const std::filesystem::path& npy, const Descriptors& d) {
  if (npy.extension() != ".npy")
    throw InvalidArgument(npy.string() + ": descriptor files end in .npy");
  const MatrixXfRowMajor lengths = d.lengths;
  nlohmann::json meta = {
      {"format", kFormat},
      {"version", kVersion},
      {"mesh_checksum", d.mesh_checksum},
      {"options", options_json(d.options, d.method)},
      {"rows", lengths.rows()},
      {"samples", lengths.cols()},
      {"vertices", d.vertices},
      {"dmax", std::vector<double>(d.dmax.data(), d.dmax.data() + d.dmax.size())},
      {"unit_radii",
       std::vector<double>(d.unit_radii.data(), d.unit_radii.data() + d.unit_radii.size())},
      {"lengths_checksum", fnv1a(lengths.data(), sizeof(float) * lengths.size())}};
  write_files_atomically(
      {{npy, [&](std::ostream& out) { write_npy_matrix(out, lengths); }},
       {sidecar_path(npy), [&](std::ostream& out) { out << meta.dump(1) << '\n'; }}});
}

Descriptors load_descriptors(const std::filesystem::path& npy) {
  const auto json_path = sidecar_path(npy);
  std::string text;
  try {
    text = detail::read_file(json_path.string());  // a device or FIFO is refused, never read
  } catch (const IoError& e) {
    throw IoError(std::string(e.what()) + " (the descriptor sidecar)");
  }
  nlohmann::json meta;
  try {
    meta = nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {
    throw FormatError(json_path.string() + ": malformed JSON: " + e.what());
  }
  const MatrixXfRowMajor lengths = read_npy_f4_matrix(npy);
  Descriptors d;
  try {
    if (meta.at("format") != kFormat || meta.at("version") != kVersion)
      throw FormatError(json_path.string() + ": not a gics descriptor sidecar (version 1)");
    if (meta.at("lengths_checksum") != fnv1a(lengths.data(), sizeof(float) * lengths.size()))
      throw FormatError(npy.string() + ": does not match its sidecar (interrupted save?)");
    const auto& o = meta.at("options");
    d.options.samples = o.at("samples");
    d.options.ls = o.at("ls");
    d.options.normalized = o.at("normalized");
    d.options.cone_radius = o.value("cone_radius", 0.0);
    d.options.components = false;
    // A user-given sampling function is not stored: its name and the radii it gave are.
    const double exponent = o.at("exponent");
    if (exponent > 0) d.options.sampling = Sampling::power(exponent);
    d.options.sampling.name = o.at("sampling");
    const auto unit = meta.at("unit_radii").get<std::vector<double>>();
    d.unit_radii =
        Eigen::Map<const Eigen::VectorXd>(unit.data(), static_cast<Eigen::Index>(unit.size()));
    d.method = parse_method(o.at("method").get<std::string>());
    d.mesh_checksum = meta.at("mesh_checksum");
    d.vertices = meta.at("vertices").get<std::vector<int>>();
    const auto dmax = meta.at("dmax").get<std::vector<double>>();
    d.dmax = Eigen::Map<const Eigen::VectorXd>(dmax.data(), static_cast<Eigen::Index>(dmax.size()));
  } catch (const nlohmann::json::exception& e) {
    throw FormatError(json_path.string() + ": malformed sidecar: " + e.what());
  }
  if (static_cast<Eigen::Index>(d.vertices.size()) != lengths.rows() ||
      d.dmax.size() != lengths.rows() || lengths.cols() != d.options.samples ||
      d.unit_radii.size() != lengths.cols())
    throw FormatError(npy.string() + ": shape does not match its sidecar");
  d.lengths = lengths;
  return d;
}

bool descriptors_match(const Descriptors& d, const Mesh& mesh, const SignatureOptions& o,
                       Method method) {
  return d.mesh_checksum == mesh.checksum() && d.method == method &&
         same_signature_options(d.options, o) &&
         static_cast<Eigen::Index>(d.vertices.size()) == mesh.n_vertices();
}

std::filesystem::path descriptor_cache_path(const std::filesystem::path& cache_dir,
                                            const Mesh& mesh, const SignatureOptions& options,
                                            Method method) {
  const std::string key = options_json(options, method).dump();
  return cache_dir / (mesh.checksum() + "-" + fnv1a(key.data(), key.size()) + ".npy");
}

std::filesystem::path default_cache_dir() {
  if (const char* dir = std::getenv("GICS_CACHE_DIR"); dir && *dir) return dir;
  if (const char* xdg = std::getenv("XDG_CACHE_HOME"); xdg && *xdg)
    return std::filesystem::path(xdg) / "gics";
  if (const char* home = std::getenv("HOME"); home && *home)
    return std::filesystem::path(home) / ".cache/gics";
  return std::filesystem::temp_directory_path() / "gics-cache";
}

Descriptors cached_descriptors(const GeodesicSolver& solver, const DescriptorOptions& options,
                               const std::filesystem::path& cache_dir) {
  const auto path =
      descriptor_cache_path(cache_dir, solver.mesh(), options.signature, solver.method());
  remove_stale_temporaries(cache_dir);
  std::error_code ec;
  if (std::filesystem::exists(path, ec)) {
    try {
      Descriptors d = load_descriptors(path);
      if (descriptors_match(d, solver.mesh(), options.signature, solver.method())) return d;
    } catch (const std::exception&) {
      // An entry that fails validation in any way (malformed, truncated, a header whose shape
      // cannot be allocated, a folder in its place) is a miss: recomputed and replaced.
    }
  }
  Descriptors d = compute_descriptors(solver, {}, options);
  try {
    std::filesystem::create_directories(cache_dir, ec);
    for (const auto& entry : {path, sidecar_path(path)})
      if (std::filesystem::is_directory(entry, ec)) std::filesystem::remove(entry, ec);
    save_descriptors(path, d);
  } catch (const Error&) {
    // Caching is an optimization: an unwritable cache folder (or an entry that is a folder
    // with files in it, which is left alone) does not fail the computation.
  }
  return d;
}

}  // namespace gics
