// SPDX-License-Identifier: MIT
#include "matches_table.h"

#include <QHeaderView>
#include <QSignalBlocker>

namespace gics::viewer {

MatchesTable::MatchesTable(QWidget* parent) : QTableWidget(0, 4, parent) {
  setObjectName("matches_table");
  setHorizontalHeaderLabels({"Shape", "Rank", "Vertex", "D_GICS"});
  horizontalHeader()->setSectionResizeMode(0, QHeaderView::Stretch);
  for (int c = 1; c < 4; ++c)
    horizontalHeader()->setSectionResizeMode(c, QHeaderView::ResizeToContents);
  verticalHeader()->setVisible(false);
  setSelectionBehavior(QAbstractItemView::SelectRows);
  setSelectionMode(QAbstractItemView::SingleSelection);
  setEditTriggers(QAbstractItemView::NoEditTriggers);
  setToolTip(
      "the best matches of every shape to the source; click a row (or press N, Shift+N) "
      "to turn the camera to it");
  connect(this, &QTableWidget::cellClicked, this, [this](int r, int) { choose(r); });
}

void MatchesTable::set_rows(const Session& session, std::vector<Session::MatchRow> rows) {
  std::vector<std::uint64_t> ids;
  for (const Session::MatchRow& r : rows) ids.push_back(session.state().shapes[r.shape].id());
  const auto same = [](const Session::MatchRow& a, const Session::MatchRow& b) {
    return a.rank == b.rank && a.vertex == b.vertex && a.distance == b.distance;
  };
  if (ids == ids_ && std::equal(rows.begin(), rows.end(), rows_.begin(), rows_.end(), same))
    return;  // nothing new: keep the selection and the scroll position
  const int current = currentRow();
  const QSignalBlocker block(this);
  rows_ = std::move(rows);
  ids_ = std::move(ids);
  setRowCount(static_cast<int>(rows_.size()));
  for (int i = 0; i < rowCount(); ++i) {
    const Session::MatchRow& r = rows_[static_cast<std::size_t>(i)];
    const auto cell = [&](int column, const QString& text, bool number) {
      auto* item = new QTableWidgetItem(text);
      if (number) item->setTextAlignment(Qt::AlignRight | Qt::AlignVCenter);
      setItem(i, column, item);
    };
    cell(0, QString::fromStdString(session.state().shapes[r.shape].name()), false);
    cell(1, QString::number(r.rank), true);
    cell(2, QString::number(r.vertex), true);
    cell(3, QString::number(r.distance, 'g', 4), true);
  }
  if (current >= 0 && current < rowCount()) setCurrentCell(current, 0);
}

void MatchesTable::choose(int r) {
  if (rows_.empty()) return;
  const int n = static_cast<int>(rows_.size());
  r = ((r % n) + n) % n;
  setCurrentCell(r, 0);
  emit match_chosen(rows_[static_cast<std::size_t>(r)]);
}

}  // namespace gics::viewer
