// SPDX-License-Identifier: MIT
// Descriptor files: FILE.npy, the plain #vertices × n float32 matrix of lengths (numpy.load
// gives it directly), and FILE.json beside it with d_max per row, the described vertex ids, the
// options, the method and the mesh checksum, so that a stale cache is detected. The viewer uses
// the same files as its cache.
#pragma once

#include "gics/core/signature/descriptors.h"

#include <filesystem>
#include <optional>

namespace gics {

/// The sidecar of a descriptor file: FILE.npy -> FILE.json.
std::filesystem::path sidecar_path(const std::filesystem::path& npy);

/// Writes FILE.npy and FILE.json together, all or nothing (write_files_atomically()): when one
/// cannot be written, neither appears and earlier files stay. The sidecar records a checksum of
/// the matrix, so a pair left inconsistent by a crash between the two renames is refused on load.
/// Throws InvalidArgument unless the path ends in .npy, IoError when writing fails.
void save_descriptors(const std::filesystem::path& npy, const Descriptors& descriptors);

/// Reads a pair written by save_descriptors(). Throws IoError (missing file) or FormatError
/// (malformed sidecar, shapes or checksum that do not match).
Descriptors load_descriptors(const std::filesystem::path& npy);

/// Whether `d` describes this mesh (checksum), with these signature options and this method.
bool descriptors_match(const Descriptors& d, const Mesh& mesh, const SignatureOptions& options,
                       Method method);

/// Where a cache of the descriptors of `mesh` lives in `cache_dir`: named by the mesh checksum
/// and a digest of the options and method.
std::filesystem::path descriptor_cache_path(const std::filesystem::path& cache_dir,
                                            const Mesh& mesh, const SignatureOptions& options,
                                            Method method);

/// The default cache folder: $GICS_CACHE_DIR, else $XDG_CACHE_HOME/gics, else ~/.cache/gics.
std::filesystem::path default_cache_dir();

/// All-vertex descriptors of the solver's mesh, read from `cache_dir` when a matching file is
/// there, else computed and saved there (a cache that cannot be written is not an error). An
/// entry that fails validation in any way (malformed or truncated, a shape that overflows,
/// another dtype, a folder in its place) is a miss: recomputed and replaced (a folder only when
/// empty). Opening the cache first removes the temporaries of killed writers from `cache_dir`
/// (remove_stale_temporaries()).
Descriptors cached_descriptors(const GeodesicSolver& solver, const DescriptorOptions& options,
                               const std::filesystem::path& cache_dir);

}  // namespace gics
