#include "project/storesql.h"

#include <QFileInfo>
#include <QSqlError>
#include <QSqlQuery>
#include <QVariant>

// The sources a person imported: recorded with the frames read from them, checked by export and
// merge.

namespace markerlabel {

using namespace storesql;

QList<Source> ProjectStore::sources() const
{
    QList<Source> result;
    QSqlQuery q(QSqlDatabase::database(m_connectionName, false));
    q.setForwardOnly(true);
    if (!q.exec(
            QStringLiteral("SELECT kind, path, identity, frames_folder FROM sources ORDER BY id")))
        return result;
    while (q.next()) {
        const std::optional<SourceKind> kind = fromKeyword<SourceKind>(q.value(0).toString());
        if (!kind)
            continue;
        const QString folder = q.value(3).toString();
        result << Source{*kind, absolutePath(q.value(1).toString()),
                         q.value(2).toString().toLatin1(),
                         folder.isEmpty() ? QString() : absolutePath(folder)};
    }
    return result;
}

bool ProjectStore::writeSources(const QList<Source> &sources)
{
    QSqlQuery q(QSqlDatabase::database(m_connectionName, false));
    q.prepare(QStringLiteral("INSERT OR IGNORE INTO sources(kind, path, identity, frames_folder)"
                             " VALUES(?, ?, ?, ?)"));
    for (const Source &s : sources) {
        q.addBindValue(keywordOf(s.kind));
        q.addBindValue(storedPath(s.path));
        q.addBindValue(notNull(QString::fromLatin1(s.identity)));
        q.addBindValue(s.framesFolder.isEmpty() ? QStringLiteral("") : storedPath(s.framesFolder));
        if (!q.exec())
            return fail(q.lastError().text());
    }
    return true;
}

bool ProjectStore::addSources(const QList<Source> &sources)
{
    return sources.isEmpty() || inTransaction([&] { return writeSources(sources); });
}

bool ProjectStore::isInsideSources(const QString &absolutePath, const QList<Source> &sources) const
{
    const QString path = QDir::cleanPath(absolutePath);
    auto under = [&](const QString &folder) {
        return !folder.isEmpty() && path.startsWith(QDir::cleanPath(folder) + u'/');
    };
    if (under(framesDir()))
        return true;
    for (const Source &s : sources) {
        if (s.kind == SourceKind::Image ? path == QDir::cleanPath(s.path)
                                        : s.kind == SourceKind::Folder && under(s.path))
            return true;
        if (under(s.framesFolder))
            return true;
    }
    return false;
}

} // namespace markerlabel
