#include "clicommon.h"

#include "bag/rosbag.h"

#include <QDateTime>

namespace markerlabel::cli {

namespace {
QString seconds(qint64 ns)
{
    return QString::number(double(ns) / 1e9, 'f', 3);
}

void printBag(const RosBag &bag, const QList<BagTopicInfo> &topics)
{
    printOut(QStringLiteral("%1: %2, %3 storage file%4")
                 .arg(bag.path(), bag.formatName())
                 .arg(bag.files().size())
                 .arg(bag.files().size() == 1 ? QString() : QStringLiteral("s")));
    qint64 first = 0, last = 0;
    for (const BagTopicInfo &t : topics) {
        first = first == 0 ? t.firstNs : std::min(first, t.firstNs);
        last = std::max(last, t.lastNs);
    }
    if (!topics.isEmpty())
        printOut(QStringLiteral("  recorded %1 to %2 UTC (%3 s)")
                     .arg(QDateTime::fromMSecsSinceEpoch(first / 1'000'000, Qt::UTC)
                              .toString(Qt::ISODateWithMs),
                          QDateTime::fromMSecsSinceEpoch(last / 1'000'000, Qt::UTC)
                              .toString(Qt::ISODateWithMs),
                          seconds(last - first)));
    QStringList others;
    for (const BagTopicInfo &t : topics) {
        if (!t.image) {
            others << QStringLiteral("%1 (%2, %3)").arg(t.name, t.type).arg(t.messageCount);
            continue;
        }
        printOut(QStringLiteral("  %1  %2  %3  %4 messages  %5  %6 s to %7 s%8")
                     .arg(t.name, t.type, t.encoding.isEmpty() ? QStringLiteral("-") : t.encoding)
                     .arg(t.messageCount)
                     .arg(t.width > 0 ? QStringLiteral("%1x%2").arg(t.width).arg(t.height)
                                      : QStringLiteral("?x?"))
                     .arg(seconds(t.firstNs - first), seconds(t.lastNs - first))
                     .arg(t.problem.isEmpty()
                              ? QString()
                              : QStringLiteral("  (cannot be imported: %1)").arg(t.problem)));
    }
    if (topics.isEmpty() || std::none_of(topics.cbegin(), topics.cend(),
                                         [](const BagTopicInfo &t) { return t.image.has_value(); }))
        printOut(QStringLiteral("  no image topics (sensor_msgs/Image or CompressedImage)"));
    if (!others.isEmpty())
        printOut(QStringLiteral("  not images: %1").arg(others.join(QLatin1String(", "))));
}
} // namespace

int runBagInfo(const QStringList &args)
{
    const QString cmd = QStringLiteral("bag-info");
    QCommandLineParser parser;
    parser.addPositionalArgument(QStringLiteral("BAG"),
                                 QStringLiteral("A rosbag2 folder, a .mcap, .db3 or ROS 1 .bag "
                                                "file."),
                                 QStringLiteral("BAG..."));
    if (int code = parse(parser, cmd,
                         QStringLiteral("List a ROS bag's topics: for image topics the type, "
                                        "encoding, message count, size and time span (seconds "
                                        "from the bag's start), so you can choose --topic for "
                                        "annotate. Reads the whole bag."),
                         args);
        code >= 0)
        return code;
    if (parser.positionalArguments().isEmpty())
        return usageError(cmd, QStringLiteral("give at least one BAG"));
    int code = kOk;
    for (const QString &path : parser.positionalArguments()) {
        QString error;
        const std::optional<RosBag> bag = RosBag::open(path, &error);
        if (!bag) {
            printErr(QStringLiteral("%1: %2").arg(path, error));
            code = kInputsFailed;
            continue;
        }
        const QList<BagTopicInfo> topics = bag->topics(&error);
        printBag(*bag, topics);
        if (!error.isEmpty()) {
            printErr(QStringLiteral("%1: %2 (listed what came before)").arg(path, error));
            code = kInputsFailed;
        }
    }
    return code;
}

} // namespace markerlabel::cli
