#pragma once

// SQL pieces the store's files share (internal to src/core/project): the filter and sort
// clauses, frame columns, and how label rows are bound and read.

#include "project/projectstore.h"

#include <QAtomicInteger>
#include <QSqlQuery>

namespace markerlabel::storesql {

extern QAtomicInteger<quint64> connectionCounter; // names of Qt Sql connections, unique per process

QString filterCondition(FrameFilter filter);
QString sortClause(FrameSort sort);
QString frameColumns();
constexpr int kFrameColumnCount = 21; // frameColumns() reads this many; queries add theirs after
Frame frameFromQuery(const QSqlQuery &q);
void bindCorners(QSqlQuery &q, const Corners &c);
Corners cornersFromQuery(const QSqlQuery &q, int first);
// Qt binds a null QString as SQL NULL; the schema wants '' for "none".
QString notNull(const QString &text);
// What the labels_fit triggers demand (storeschema.cpp), for suggestions: one that cannot be
// placed on its frame's image is left out, not a reason to fail the batch it came in.
bool labelFitsFrame(const Label &l, int width, int height);
// The one INSERT for label rows written by detection, import and suggestions.
extern const QString insertLabelSql;
void bindLabel(QSqlQuery &q, qint64 frameId, const Label &l);
extern const QString labelColumns; // what labelFromQuery reads, in its order
Label labelFromQuery(const QSqlQuery &q);
bool looksLikeSqlite(const QString &path, QString *error);

} // namespace markerlabel::storesql
