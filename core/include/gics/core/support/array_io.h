// SPDX-License-Identifier: MIT
// Per-vertex arrays on disk: NumPy .npy (for Python users) and .csv (for everything else).
#pragma once

#include <Eigen/Core>

#include <filesystem>
#include <ostream>
#include <string>
#include <string_view>

namespace gics {

/// Writes `values` (e.g. #V distances) as NumPy .npy format 1.0: dtype '<f8', C order, shape
/// (n,), the header padded with spaces to a multiple of 64 bytes exactly as numpy.save (≥ 1.24)
/// lays it out. Throws IoError when the stream fails.
void write_npy(std::ostream& out, const Eigen::VectorXd& values);

/// Row-major float32 matrix, the layout of a descriptor file.
using MatrixXfRowMajor = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

/// Writes a #rows × #cols float32 matrix as .npy 1.0: dtype '<f4', C order, shape (rows, cols),
/// so numpy.load gives it directly. Throws IoError when the stream fails.
void write_npy_matrix(std::ostream& out, const MatrixXfRowMajor& values);

/// Reads a 2-D '<f4' C-order .npy file (format 1.0 or 2.0) as written by write_npy() or numpy.
/// Throws IoError (unreadable) or FormatError (not .npy, other dtype or rank, truncated).
MatrixXfRowMajor read_npy_f4_matrix(const std::filesystem::path& path);

/// Reads a 1-D (or one-column) '<f8' or '<f4' .npy file, e.g. a distance field or per-vertex
/// values written by write_vector(). Throws IoError or FormatError.
Eigen::VectorXd read_npy_vector(const std::filesystem::path& path);

/// Reads per-vertex values from .npy (read_npy_vector) or text (.csv, .txt: one value a line,
/// as write_csv() writes them and numpy.savetxt does; '#' comments and blank lines skipped),
/// chosen by the extension (case-insensitive). Throws IoError, FormatError naming file:line,
/// or InvalidArgument for another extension.
Eigen::VectorXd read_vector(const std::filesystem::path& path);

/// Writes one value a line in the shortest form that reads back to the same double
/// (std::to_chars); infinities as "inf" / "-inf", NaN as "nan".
void write_csv(std::ostream& out, const Eigen::VectorXd& values);

/// One value formatted as write_csv() formats it.
std::string format_value(double value);

/// Writes `values` to `path` as .npy or .csv, chosen by the extension (case-insensitive), through
/// write_file_atomically(): no partial file is ever left. Throws InvalidArgument for any other
/// extension, IoError when the file cannot be written.
void write_vector(const std::filesystem::path& path, const Eigen::VectorXd& values);
/// Throws what write_vector() throws for an extension it cannot write: for checking an output
/// name before the work that fills it.
void check_vector_path(const std::filesystem::path& path);

}  // namespace gics
