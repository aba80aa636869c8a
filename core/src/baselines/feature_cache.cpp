// SPDX-License-Identifier: MIT
#include "gics/core/baselines/feature_cache.h"

#include "gics/core/signature/descriptor_io.h"
#include "gics/core/support/array_io.h"
#include "gics/core/support/atomic_file.h"
#include "gics/core/support/error.h"
#include "support/fnv1a.h"
#include "support/regular_file.h"

#include <nlohmann/json.hpp>

#include <cstdio>

namespace gics {
namespace {

constexpr const char* kFormat = "gics-features";
constexpr int kVersion = 1;

std::string fnv1a(const void* data, size_t bytes) {
  return detail::fnv1a_hex(data, bytes);
}

nlohmann::json key_json(const Mesh& mesh, const Descriptor& descriptor, Method method) {
  return {{"format", kFormat},
          {"version", kVersion},
          {"descriptor", descriptor.name()},
          {"dimensions", descriptor.dimensions()},
          {"method", std::string(to_string(method))},
          {"mesh_checksum", mesh.checksum()}};
}

/// The cached rows when the entry exists and matches `key`; an empty matrix otherwise.
FeatureMatrix load_entry(const std::filesystem::path& npy, const nlohmann::json& key,
                         int n_vertices) {
  std::error_code ec;
  if (!std::filesystem::exists(npy, ec)) return {};
  try {
    // Read as a regular file, or not at all: a FIFO left in the cache must not block.
    const nlohmann::json meta =
        nlohmann::json::parse(detail::read_file(sidecar_path(npy).string()));
    if (meta.at("key") != key) return {};
    FeatureMatrix rows = read_npy_f4_matrix(npy);
    if (rows.rows() != n_vertices || rows.cols() != key.at("dimensions").get<int>() ||
        meta.at("rows_checksum") != fnv1a(rows.data(), sizeof(float) * rows.size()))
      return {};
    return rows;
  } catch (const std::exception&) {
    return {};  // damaged or stale: recompute and replace
  }
}

}  // namespace

std::filesystem::path feature_cache_path(const std::filesystem::path& cache_dir, const Mesh& mesh,
                                         const Descriptor& descriptor, Method method) {
  const std::string key = key_json(mesh, descriptor, method).dump();
  return cache_dir / (mesh.checksum() + "-" + fnv1a(key.data(), key.size()) + ".npy");
}

FeatureMatrix cached_features(const Descriptor& descriptor, const GeodesicSolver& solver,
                              const std::filesystem::path& cache_dir, int threads,
                              const Progress& progress, bool* cached) {
  const Mesh& mesh = solver.mesh();
  const nlohmann::json key = key_json(mesh, descriptor, solver.method());
  const auto path = cache_dir.empty()
                        ? std::filesystem::path()
                        : feature_cache_path(cache_dir, mesh, descriptor, solver.method());
  if (!path.empty()) {
    remove_stale_temporaries(cache_dir);
    FeatureMatrix rows = load_entry(path, key, mesh.n_vertices());
    if (rows.rows() > 0) {
      if (cached) *cached = true;
      if (progress) progress(1.0);
      return rows;
    }
  }
  if (cached) *cached = false;
  FeatureMatrix rows =
      descriptor.compute(mesh, {}, {.solver = &solver, .threads = threads, .progress = progress});
  if (path.empty()) return rows;
  try {
    std::error_code ec;
    std::filesystem::create_directories(cache_dir, ec);
    const nlohmann::json meta = {
        {"key", key}, {"rows_checksum", fnv1a(rows.data(), sizeof(float) * rows.size())}};
    for (const auto& entry : {path, sidecar_path(path)})
      if (std::filesystem::is_directory(entry, ec)) std::filesystem::remove(entry, ec);
    write_files_atomically(
        {{path, [&](std::ostream& out) { write_npy_matrix(out, rows); }},
         {sidecar_path(path), [&](std::ostream& out) { out << meta.dump(1) << '\n'; }}});
  } catch (const Error&) {
    // Caching is an optimization: an unwritable cache folder (or an entry that is a folder
    // with files in it, which is left alone) does not fail the computation.
  }
  return rows;
}

}  // namespace gics
