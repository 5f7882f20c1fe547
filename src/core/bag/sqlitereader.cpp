#include "bag/bagstorage.h"

#include <QAtomicInteger>
#include <QFileInfo>
#include <QHash>
#include <QSqlDatabase>
#include <QSqlError>
#include <QSqlQuery>
#include <QSqlRecord>
#include <QUrl>
#include <QVariant>

// rosbag2's SQLite storage (rosbag2_storage_sqlite3): `topics` and `messages` in every version;
// `message_definitions` from Iron on (schema 4). `data` is the CDR message with its 4-byte
// encapsulation header; `timestamp` the receive time in nanoseconds.

namespace markerlabel {

namespace {
QAtomicInteger<quint64> bagConnectionCounter;

class SqliteReader : public BagStorageReader
{
public:
    explicit SqliteReader(QString file)
        : m_file(std::move(file))
        , m_connectionName(QStringLiteral("markerlabel-bag-%1").arg(++bagConnectionCounter))
    {
        m_bytesTotal = QFileInfo(m_file).size();
    }
    ~SqliteReader() override
    {
        if (QSqlDatabase::contains(m_connectionName)) {
            QSqlDatabase::database(m_connectionName, false).close();
            QSqlDatabase::removeDatabase(m_connectionName);
        }
    }
    QString positionWord() const override { return QStringLiteral("message id"); }

    bool read(const Visitor &visit) override
    {
        if (!open() || !readTopics())
            return false;
        QSqlQuery q(QSqlDatabase::database(m_connectionName, false));
        q.setForwardOnly(true); // rows stream from SQLite; a large bag is not held in memory
        if (!q.exec(QStringLiteral("SELECT topic_id, timestamp, data, id FROM messages"
                                   " ORDER BY timestamp, id")))
            return fail(QStringLiteral("cannot read its messages: %1").arg(q.lastError().text()));
        qint64 lastId = 0;
        while (q.next()) {
            const qint64 id = q.value(3).toLongLong();
            const auto topic = m_topicIndex.constFind(q.value(0).toLongLong());
            if (topic == m_topicIndex.cend())
                return fail(QStringLiteral("message id %1 names topic id %2, which is not in its "
                                           "topics table")
                                .arg(id)
                                .arg(q.value(0).toLongLong()));
            const QByteArray data = q.value(2).toByteArray();
            m_bytesRead += data.size();
            lastId = id;
            if (!visit(BagRecord{*topic, q.value(1).toLongLong(), data, id}))
                return true;
        }
        if (q.lastError().isValid())
            return fail(QStringLiteral("damaged after message id %1: %2")
                            .arg(lastId)
                            .arg(q.lastError().text()));
        return true;
    }

private:
    bool open()
    {
        // immutable: a bag on read-only media (or a WAL file without its -shm) opens, and
        // SQLite never writes beside it.
        QSqlDatabase db = QSqlDatabase::addDatabase(QStringLiteral("QSQLITE"), m_connectionName);
        QUrl url = QUrl::fromLocalFile(QFileInfo(m_file).absoluteFilePath());
        url.setQuery(QStringLiteral("immutable=1"));
        db.setDatabaseName(url.toString(QUrl::FullyEncoded));
        db.setConnectOptions(QStringLiteral("QSQLITE_OPEN_URI;QSQLITE_OPEN_READONLY"));
        if (!db.open())
            return fail(QStringLiteral("cannot open as SQLite: %1").arg(db.lastError().text()));
        const QStringList tables = db.tables();
        if (!tables.contains(QStringLiteral("topics")) ||
            !tables.contains(QStringLiteral("messages")))
            return fail(tables.isEmpty() && !QFileInfo(m_file).isReadable()
                            ? QStringLiteral("cannot be read")
                            : QStringLiteral("is no rosbag2 SQLite bag: it has no topics and "
                                             "messages tables"));
        return true;
    }

    bool readTopics()
    {
        QSqlDatabase db = QSqlDatabase::database(m_connectionName, false);
        QHash<QString, QString> definitions; // type -> .msg text (schema 4 on)
        if (db.tables().contains(QStringLiteral("message_definitions"))) {
            QSqlQuery d(db);
            if (d.exec(QStringLiteral("SELECT topic_type, encoding, encoded_message_definition"
                                      " FROM message_definitions")))
                while (d.next())
                    if (d.value(1).toString() == u"ros2msg")
                        definitions.insert(d.value(0).toString(), d.value(2).toString());
        }
        QSqlQuery q(db);
        if (!q.exec(QStringLiteral("SELECT id, name, type, serialization_format FROM topics"
                                   " ORDER BY id")))
            return fail(QStringLiteral("cannot read its topics: %1").arg(q.lastError().text()));
        while (q.next()) {
            BagConnection c;
            c.topic = q.value(1).toString();
            c.type = q.value(2).toString();
            c.definition = definitions.value(c.type);
            c.serializationKnown = q.value(3).toString() == u"cdr";
            m_topicIndex.insert(q.value(0).toLongLong(), int(m_connections.size()));
            m_connections.append(c);
        }
        return true;
    }

    QString m_file;
    QString m_connectionName;
    QHash<qint64, int> m_topicIndex;
};
} // namespace

std::unique_ptr<BagStorageReader> makeSqliteReader(const QString &file)
{
    return std::make_unique<SqliteReader>(file);
}

} // namespace markerlabel
