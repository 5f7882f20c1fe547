#include "media/bagimporter.h"

#include "bag/rosbag.h"
#include "files/regularfile.h"
#include "media/framewriter.h"
#include "media/imageheader.h"
#include "media/imageio.h"
#include "media/importer.h"

#include <QCryptographicHash>
#include <QDir>
#include <QFile>
#include <QHash>

#include <algorithm>

#include <opencv2/core.hpp>

namespace markerlabel {

namespace {
QString shortHash(const QString &text, int length)
{
    return QString::fromLatin1(
        QCryptographicHash::hash(text.toUtf8(), QCryptographicHash::Sha1).toHex().left(length));
}

// "/camera/image_raw" -> "camera_image_raw-<hash>": one folder per topic, and two topics that
// differ only in '/' against '_' never share one.
QString topicFolderName(const QString &topic)
{
    QString slug;
    for (const QChar c : topic)
        slug += c.isLetterOrNumber() || c == u'-' ? c : QChar(u'_');
    while (slug.startsWith(u'_'))
        slug.remove(0, 1);
    return QStringLiteral("%1-%2").arg(fitToBytes(slug, 100), shortHash(topic, 6));
}

struct TopicState {
    bool refused = false;
    qint64 messages = 0; // of this topic in the time window
    int frames = 0;
    int failed = 0;
    QString firstFailure;
    QString folder;
    // How often each record time has come so far in the whole bag (window or not): the n-th
    // message at a time already seen is stored as "<time>_<n>", wherever it lies in the bag.
    QHash<qint64, int> seenTimes;
    int order = 0; // first seen
    QString type;
};

// One bag's import as steps: window, then every message, then the summary.
class BagImportRun
{
public:
    BagImportRun(const BagImportOptions &options, const RosBag &bag, ImportResult &result,
                 const BagImporter::Progress &progress)
        : m_options(options)
        , m_bag(bag)
        , m_result(result)
        , m_progress(progress)
        , m_firstFrame(result.frames.size())
    {}

    void run()
    {
        QString error;
        const std::optional<QByteArray> identity = m_bag.identity(&error);
        if (!identity)
            return problem(error);
        m_identity = *identity;
        if (!chooseWindow())
            return;
        m_folder = framesFolder();
        for (const Source &known : m_options.knownSources)
            if (known.kind == SourceKind::Bag && known.path == m_bag.path() &&
                known.framesFolder != m_folder && !known.framesFolder.isEmpty())
                m_earlierFolders << known.framesFolder;
        m_result.sources << Source{SourceKind::Bag, m_bag.path(), m_identity, m_folder};
        const bool ok = m_bag.read([this](const RosBag::Message &m) { return visit(m); }, &error,
                                   [this](qint64 done, qint64 total) {
                                       m_bytesDone = done;
                                       m_bytesTotal = total;
                                       return keepGoing();
                                   });
        m_writer.drain();
        if (!ok)
            problem(QStringLiteral("%1; the %2 frames before it are kept")
                        .arg(error)
                        .arg(m_result.frames.size() - m_firstFrame));
        finish();
    }

private:
    void problem(const QString &message) { m_result.problems.append({m_bag.path(), message}); }

    // One folder per recording: the same bag under any name (a copy, a link) finds the folder
    // it had, a new recording saved under an old name gets its own. A bag imported before its
    // identity was recorded keeps its folder (its frames are checked by their bytes).
    QString framesFolder() const
    {
        for (const Source &known : m_options.knownSources)
            if (known.kind == SourceKind::Bag && known.identity == m_identity)
                return known.framesFolder;
        for (const Source &known : m_options.knownSources)
            if (known.kind == SourceKind::Bag && known.identity.isEmpty() &&
                known.path == m_bag.path())
                return known.framesFolder;
        return QDir(m_options.framesDir)
            .filePath(QStringLiteral("%1-%2").arg(fitToBytes(m_bag.name(), 100),
                                                  QString::fromLatin1(m_identity.left(10))));
    }

    bool chooseWindow()
    {
        const bool needsSpan = m_options.shardCount > 1;
        const bool needsStart = needsSpan || m_options.startSeconds || m_options.endSeconds;
        if (!needsStart)
            return true;
        qint64 start = m_bag.startNs().value_or(0);
        qint64 duration = m_bag.durationNs().value_or(0);
        if (!m_bag.startNs() || (needsSpan && !m_bag.durationNs())) {
            // No metadata.yaml: one pass over the record times first.
            qint64 first = std::numeric_limits<qint64>::max(), last = 0;
            QString error;
            m_bag.read(
                [&](const RosBag::Message &m) {
                    first = std::min(first, m.timestampNs);
                    last = std::max(last, m.timestampNs);
                    return true;
                },
                &error);
            if (first > last) {
                problem(error.isEmpty() ? QStringLiteral("has no messages") : error);
                return false;
            }
            start = first;
            duration = last - first;
        }
        m_base = start;
        const auto ns = [](double seconds) { return qint64(seconds * 1e9); };
        m_windowStart = start + (m_options.startSeconds ? ns(*m_options.startSeconds) : 0);
        m_windowEnd = m_options.endSeconds ? start + ns(*m_options.endSeconds)
                                           : std::numeric_limits<qint64>::max();
        if (needsSpan) {
            const int n = m_options.shardCount, i = m_options.shardIndex;
            const qint64 sliceStart = start + qint64(double(duration) * (i - 1) / n);
            const qint64 sliceEnd =
                i == n ? std::numeric_limits<qint64>::max()
                       : start + qint64(double(duration) * i / n) - 1; // halves never overlap
            m_windowStart = std::max(m_windowStart, sliceStart);
            m_windowEnd = std::min(m_windowEnd, sliceEnd);
        }
        return true;
    }

    bool wanted(const RosBag::Message &m) const
    {
        if (!m_options.topics.isEmpty())
            return m_options.topics.contains(m.connection.topic);
        return rosImageTypeOf(m.connection.type).has_value();
    }

    bool visit(const RosBag::Message &m)
    {
        if (!m_base)
            m_base = m_bag.startNs().value_or(m.timestampNs);
        auto it = m_topics.find(m.connection.topic);
        if (it == m_topics.end()) {
            TopicState state;
            state.order = int(m_topics.size());
            state.type = m.connection.type;
            it = m_topics.insert(m.connection.topic, state);
            if (wanted(m))
                admitTopic(m, *it);
        }
        TopicState &topic = *it;
        if (!wanted(m) || topic.refused)
            return true;
        const int repeat = topic.seenTimes[m.timestampNs]++;
        if (m.timestampNs < m_windowStart || m.timestampNs > m_windowEnd)
            return true;
        if (topic.messages++ % m_options.every == 0)
            addFrame(m, topic, repeat);
        return true;
    }

    void admitTopic(const RosBag::Message &m, TopicState &topic)
    {
        topic.folder = QDir(m_folder).filePath(topicFolderName(m.connection.topic));
        removeStaleTemporaries(topic.folder); // of a run killed while it wrote a frame
        // Two names that differ only in bytes that are not UTF-8 would read as one topic.
        if (m.connection.topic.contains(QChar::ReplacementCharacter)) {
            topic.refused = true;
            problem(QStringLiteral("topic %1: its name is not valid UTF-8 (shown with U+FFFD); not "
                                   "imported")
                        .arg(m.connection.topic));
            return;
        }
        if (!rosImageTypeOf(m.connection.type)) {
            topic.refused = true;
            problem(QStringLiteral("topic %1 is %2, not sensor_msgs/Image or CompressedImage; not "
                                   "imported")
                        .arg(m.connection.topic, m.connection.type));
            return;
        }
        const QString refusal = imageTopicRefusal(m.connection, *rosImageTypeOf(m.connection.type));
        if (!refusal.isEmpty()) {
            topic.refused = true;
            problem(QStringLiteral("topic %1 (%2): %3; not imported")
                        .arg(m.connection.topic, m.connection.type, refusal));
        }
    }

    void addFrame(const RosBag::Message &m, TopicState &topic, int repeat)
    {
        const RosImageType type = *rosImageTypeOf(m.connection.type);
        QString error;
        const std::optional<RosImageMessage> image =
            decodeRosImage(m.data, type, m.connection.serialization, &error);
        FrameWriter::Frame frame;
        QString suffix;
        if (image && type == RosImageType::Compressed) {
            suffix = compressedImageSuffix(*image);
            if (suffix.isEmpty())
                error = QStringLiteral("format '%1': its data is no JPEG, PNG or TIFF file")
                            .arg(image->format);
            else if (error = headerRefusal(image->data); !error.isEmpty())
                suffix.clear();
            else
                frame.bytes = image->data.toByteArray(); // byte for byte as recorded
        } else if (image) {
            // PNG: lossless, also 16-bit.
            frame.pixels = rawImageToMat(*image, &error, kMaxImagePixels);
            if (!frame.pixels.empty())
                suffix = QStringLiteral("png");
            if (error.startsWith(
                    QLatin1String("image encoding"))) { // the whole topic is unreadable
                topic.refused = true;
                problem(
                    QStringLiteral("topic %1: %2; not imported").arg(m.connection.topic, error));
                return;
            }
        }
        if (suffix.isEmpty()) {
            if (topic.failed++ == 0)
                topic.firstFailure = QStringLiteral("%1: %2").arg(m.where(), error);
            return;
        }
        writeFrame(m, repeat, *image, std::move(frame), suffix);
    }

    // A compressed frame whose header claims more than an image may have is never written: it
    // would only be refused (or exhaust memory) when it is decoded.
    static QString headerRefusal(QByteArrayView data)
    {
        const ImageHeaderInfo header = readImageHeader(data);
        if (!header.ok())
            return header.error;
        const qint64 pixels = qint64(header.size.width()) * header.size.height();
        if (pixels > kMaxImagePixels)
            return QStringLiteral("image is %1x%2 (%3 MP), over the %4 MP limit")
                .arg(header.size.width())
                .arg(header.size.height())
                .arg(pixels / 1'000'000)
                .arg(kMaxImagePixels / 1'000'000);
        return {};
    }

    void writeFrame(const RosBag::Message &m, int repeat, const RosImageMessage &image,
                    FrameWriter::Frame frame, const QString &suffix)
    {
        const TopicState &topic = m_topics[m.connection.topic];
        const QString stem = repeat == 0 ? QString::number(m.timestampNs)
                                         : QStringLiteral("%1_%2").arg(m.timestampNs).arg(repeat);
        frame.file = QDir(topic.folder).filePath(stem + u'.' + suffix);
        const QString underFolder = QDir(m_folder).relativeFilePath(frame.file);
        for (const QString &earlier : m_earlierFolders)
            frame.earlierAt << QDir(earlier).filePath(underFolder);
        NewFrame f;
        f.absolutePath = frame.file;
        f.displayName = QStringLiteral("%1%2 @ %3 s")
                            .arg(m_bag.name(), m.connection.topic)
                            .arg(double(m.timestampNs - *m_base) / 1e9, 0, 'f', 3);
        f.groupKey =
            QStringLiteral("bag:%1|%2").arg(QString::fromLatin1(m_identity), m.connection.topic);
        f.groupOrder = m.timestampNs;
        f.bag = BagOrigin{m_bag.path(), m.connection.topic, m.timestampNs, image.stampNs,
                          image.frameId};
        m_writer.submit(std::move(frame), [this, f](const FrameWriter::Written &written) mutable {
            TopicState &state = m_topics[f.bag->topic]; // looked up: the hash may have grown
            if (!written.error.isEmpty()) {
                if (state.failed++ == 0)
                    state.firstFailure = written.error;
                return;
            }
            f.absolutePath = written.file;
            m_result.frames.append(f);
            ++state.frames;
        });
    }

    bool keepGoing()
    {
        // In MiB of the bag: what the CLI's bar counts for a bag.
        const int total = int(std::max<qint64>(1, m_bytesTotal >> 20));
        if (m_progress &&
            !m_progress(int(std::min<qint64>(m_bytesDone >> 20, total)), total, m_bag.name())) {
            m_result.cancelled = true;
            return false;
        }
        return true;
    }

    void finish()
    {
        m_writer.drain();
        QStringList imported, skipped;
        for (auto it = m_topics.cbegin(); it != m_topics.cend(); ++it) {
            if (it->failed > 0)
                problem(QStringLiteral("topic %1: %2 of its messages could not be read (the first: "
                                       "%3)")
                            .arg(it.key())
                            .arg(it->failed)
                            .arg(it->firstFailure));
            if (it->frames > 0)
                imported
                    << QStringLiteral("%1 (%2, %3 frames)").arg(it.key(), it->type).arg(it->frames);
            else if (m_options.topics.isEmpty() && !rosImageTypeOf(it->type))
                skipped << it.key();
        }
        for (const QString &topic : m_options.topics)
            if (!m_topics.contains(topic))
                problem(QStringLiteral("has no topic %1 (its topics: %2)")
                            .arg(topic, QStringList(m_topics.keys()).join(QLatin1String(", "))));
        std::sort(imported.begin(), imported.end());
        m_result.notes << QStringLiteral("%1: imported %2%3")
                              .arg(m_bag.path(),
                                   imported.isEmpty() ? QStringLiteral("no image topic")
                                                      : imported.join(QLatin1String(", ")),
                                   skipped.isEmpty() ? QString()
                                                     : QStringLiteral("; not images: %1")
                                                           .arg(skipped.join(QLatin1String(", "))));
        // Time order per topic (a bag may store messages slightly out of order).
        std::stable_sort(m_result.frames.begin() + m_firstFrame, m_result.frames.end(),
                         [this](const NewFrame &a, const NewFrame &b) {
                             const int ta = m_topics.value(a.bag->topic).order;
                             const int tb = m_topics.value(b.bag->topic).order;
                             return ta != tb ? ta < tb : a.groupOrder < b.groupOrder;
                         });
    }

    const BagImportOptions &m_options;
    const RosBag &m_bag;
    ImportResult &m_result;
    const BagImporter::Progress &m_progress;
    qsizetype m_firstFrame;
    QByteArray m_identity;
    QString m_folder;
    QStringList m_earlierFolders; // of earlier recordings under this bag's name
    QHash<QString, TopicState> m_topics;
    FrameWriter m_writer;
    std::optional<qint64> m_base;
    qint64 m_windowStart = std::numeric_limits<qint64>::min();
    qint64 m_windowEnd = std::numeric_limits<qint64>::max();
    qint64 m_bytesDone = 0;
    qint64 m_bytesTotal = 0;
};
} // namespace

BagImporter::BagImporter(BagImportOptions options)
    : m_options(std::move(options))
{
    m_options.every = std::max(1, m_options.every);
    m_options.shardCount = std::max(1, m_options.shardCount);
    m_options.shardIndex = std::clamp(m_options.shardIndex, 1, m_options.shardCount);
}

void BagImporter::import(const QString &bagPath, ImportResult &result,
                         const Progress &progress) const
{
    QString error;
    const std::optional<RosBag> bag = RosBag::open(bagPath, &error);
    if (!bag) {
        result.problems.append({bagPath, error});
        return;
    }
    BagImportRun(m_options, *bag, result, progress).run();
}

} // namespace markerlabel
