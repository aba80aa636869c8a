// SPDX-License-Identifier: MIT
// The Matches table: every shape's best matches to the source (shape, rank, vertex, D_GICS),
// best first. Activating a row asks to turn the camera to that match.
#pragma once

#include "session.h"

#include <QTableWidget>

#include <vector>

namespace gics::viewer {

class MatchesTable : public QTableWidget {
  Q_OBJECT

 public:
  explicit MatchesTable(QWidget* parent = nullptr);

  /// Shows `rows` (names from `session`); keeps the current row where the same match stays.
  void set_rows(const Session& session, std::vector<Session::MatchRow> rows);
  const std::vector<Session::MatchRow>& rows() const { return rows_; }
  /// Makes row `r` current (wrapping around) and emits match_chosen.
  void choose(int r);

 signals:
  void match_chosen(const Session::MatchRow& row);

 private:
  std::vector<Session::MatchRow> rows_;
  std::vector<std::uint64_t> ids_;  // the shapes' ids of rows_, to tell a change
};

}  // namespace gics::viewer
