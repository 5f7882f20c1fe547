#include "export/yoloformat.h"

#include <QRegularExpression>

#include <algorithm>

namespace markerlabel {

QString keyword(YoloFormat format)
{
    switch (format) {
    case YoloFormat::Detect:
        return QStringLiteral("detect");
    case YoloFormat::Obb:
        return QStringLiteral("obb");
    case YoloFormat::Pose:
        return QStringLiteral("pose");
    }
    return {};
}

std::optional<YoloFormat> yoloFormatFromString(const QString &text)
{
    for (YoloFormat f : {YoloFormat::Detect, YoloFormat::Obb, YoloFormat::Pose})
        if (text == keyword(f))
            return f;
    return std::nullopt;
}

int YoloFormatIo::columns(YoloFormat format)
{
    switch (format) {
    case YoloFormat::Detect:
        return 5;
    case YoloFormat::Obb:
        return 9;
    case YoloFormat::Pose:
        return 17;
    }
    return 0;
}

namespace {
QString number(double v) { return QString::number(std::clamp(v, 0.0, 1.0), 'f', 6); }
} // namespace

QString YoloFormatIo::formatLine(YoloFormat format, int classIndex, const Corners &corners, QSize size)
{
    const double w = size.width(), h = size.height();
    QStringList parts{QString::number(classIndex)};
    if (format == YoloFormat::Detect) {
        const QRectF box = boundingBox(corners).intersected(QRectF(0, 0, w, h));
        parts << number(box.center().x() / w) << number(box.center().y() / h) << number(box.width() / w)
              << number(box.height() / h);
        return parts.join(u' ');
    }
    // Corners as written (clamped, 6 decimals); a pose box is derived from exactly these, so
    // reading the line back and writing it again gives the same text.
    std::array<QPointF, 4> n;
    for (int i = 0; i < 4; ++i)
        n[i] = QPointF(number(corners[i].x() / w).toDouble(), number(corners[i].y() / h).toDouble());
    if (format == YoloFormat::Pose) {
        const QRectF box = boundingBox(n);
        parts << number(box.center().x()) << number(box.center().y()) << number(box.width()) << number(box.height());
    }
    for (const QPointF &p : n) {
        parts << number(p.x()) << number(p.y());
        if (format == YoloFormat::Pose)
            parts << QStringLiteral("2"); // visible
    }
    return parts.join(u' ');
}

std::optional<YoloLabel> YoloFormatIo::parseLine(const QString &line, QSize size, QString *error, YoloFormat *format)
{
    auto fail = [&](const QString &message) -> std::optional<YoloLabel> {
        if (error)
            *error = message;
        return std::nullopt;
    };
    const QStringList parts = line.simplified().split(u' ', Qt::SkipEmptyParts);
    YoloFormat kind;
    if (parts.size() == 5)
        kind = YoloFormat::Detect;
    else if (parts.size() == 9)
        kind = YoloFormat::Obb;
    else if (parts.size() == 17)
        kind = YoloFormat::Pose;
    else
        return fail(QStringLiteral("%1 columns (detect has 5, obb 9, pose 17)").arg(parts.size()));
    bool ok = false;
    YoloLabel label;
    label.classIndex = parts[0].toInt(&ok);
    if (!ok || label.classIndex < 0)
        return fail(QStringLiteral("class '%1' is not a non-negative integer").arg(parts[0]));
    QList<double> v;
    for (qsizetype i = 1; i < parts.size(); ++i) {
        const double x = parts[i].toDouble(&ok);
        if (!ok || !std::isfinite(x))
            return fail(QStringLiteral("'%1' is not a number").arg(parts[i]));
        const bool visibility = kind == YoloFormat::Pose && i >= 5 && (i - 5) % 3 == 2;
        if (visibility && x != 0 && x != 1 && x != 2)
            return fail(QStringLiteral("keypoint visibility %1 is not 0, 1 or 2").arg(parts[i]));
        if (!visibility && (x < -0.01 || x > 1.01))
            return fail(QStringLiteral("value %1 is outside [0, 1]").arg(parts[i]));
        v << x;
    }
    const double w = size.width(), h = size.height();
    if (kind == YoloFormat::Detect) {
        const QRectF box(QPointF((v[0] - v[2] / 2) * w, (v[1] - v[3] / 2) * h), QSizeF(v[2] * w, v[3] * h));
        label.corners = {box.topLeft(), box.topRight(), box.bottomRight(), box.bottomLeft()};
    } else {
        const int first = kind == YoloFormat::Obb ? 0 : 4;
        const int stride = kind == YoloFormat::Obb ? 2 : 3;
        for (int i = 0; i < 4; ++i)
            label.corners[i] = QPointF(v[first + i * stride] * w, v[first + i * stride + 1] * h);
    }
    // A box without area labels nothing; written back it would become "0 0 0 0 0".
    const QRectF extent = boundingBox(label.corners);
    if (!(extent.width() > 0) || !(extent.height() > 0))
        return fail(QStringLiteral("the box has zero width or height"));
    if (format)
        *format = kind;
    return label;
}

QString YoloFormatIo::writeDataYaml(const DataYaml &yaml, const QStringList &headerComments)
{
    QStringList lines;
    for (const QString &c : headerComments)
        lines << QStringLiteral("# ") + c;
    auto quoted = [](QString s) { return u'\'' + s.replace(u'\'', QStringLiteral("''")) + u'\''; };
    if (!yaml.path.isEmpty())
        lines << QStringLiteral("path: %1").arg(quoted(yaml.path));
    for (const char *split : {"train", "val", "test"}) {
        const QString key = QString::fromLatin1(split);
        if (!yaml.splits.contains(key))
            continue;
        const QStringList folders = yaml.splits.value(key);
        if (folders.size() == 1) {
            lines << QStringLiteral("%1: %2").arg(key, quoted(folders.first()));
        } else { // several folders or list files, or none: a flow list
            QStringList items;
            for (const QString &f : folders)
                items << quoted(f);
            lines << QStringLiteral("%1: [%2]").arg(key, items.join(QStringLiteral(", ")));
        }
    }
    lines << QStringLiteral("nc: %1").arg(yaml.names.size());
    lines << QStringLiteral("names:");
    for (auto it = yaml.names.cbegin(); it != yaml.names.cend(); ++it)
        lines << QStringLiteral("  %1: %2").arg(it.key()).arg(quoted(it.value()));
    if (!yaml.kptShape.isEmpty()) {
        lines << QStringLiteral("kpt_shape: %1").arg(yaml.kptShape);
        lines << QStringLiteral("flip_idx: [1, 0, 3, 2]"); // a mirrored marker swaps TL/TR and BR/BL
    }
    return lines.join(u'\n') + u'\n';
}

namespace {
QString unquote(QString s)
{
    s = s.trimmed();
    if (s.size() >= 2 && ((s.startsWith(u'\'') && s.endsWith(u'\'')) || (s.startsWith(u'"') && s.endsWith(u'"'))))
        return s.mid(1, s.size() - 2).replace(QStringLiteral("''"), QStringLiteral("'"));
    return s;
}

QString stripComment(const QString &line)
{
    bool inSingle = false, inDouble = false;
    for (qsizetype i = 0; i < line.size(); ++i) {
        const QChar c = line[i];
        if (c == u'\'' && !inDouble)
            inSingle = !inSingle;
        else if (c == u'"' && !inSingle)
            inDouble = !inDouble;
        else if (c == u'#' && !inSingle && !inDouble && (i == 0 || line[i - 1].isSpace()))
            return line.left(i);
    }
    return line;
}

// "[a, 'b, c']" or "{0: 'x, y'}": items split at commas outside quotes.
QStringList flowList(const QString &text)
{
    QString inner = text.trimmed();
    inner = inner.mid(1, inner.size() - 2);
    QStringList items;
    QString current;
    bool inSingle = false, inDouble = false;
    for (const QChar c : std::as_const(inner)) {
        if (c == u'\'' && !inDouble)
            inSingle = !inSingle;
        else if (c == u'"' && !inSingle)
            inDouble = !inDouble;
        if (c == u',' && !inSingle && !inDouble) {
            if (!current.trimmed().isEmpty())
                items << unquote(current);
            current.clear();
        } else {
            current += c;
        }
    }
    if (!current.trimmed().isEmpty())
        items << unquote(current);
    return items;
}

bool isSplitKey(const QString &key)
{
    return key == QLatin1String("train") || key == QLatin1String("val") || key == QLatin1String("test");
}
} // namespace

std::optional<YoloFormatIo::DataYaml> YoloFormatIo::readDataYaml(const QString &text, QString *error)
{
    DataYaml yaml;
    auto fail = [&](int line, const QString &message) -> std::optional<DataYaml> {
        if (error)
            *error = QStringLiteral("line %1: %2").arg(line).arg(message);
        return std::nullopt;
    };
    const QStringList lines = text.split(u'\n');
    QString block; // the top-level key whose indented children we are reading
    int listIndex = 0;
    for (int n = 0; n < lines.size(); ++n) {
        const QString raw = stripComment(lines[n]);
        if (raw.trimmed().isEmpty())
            continue;
        const bool indented = raw.startsWith(u' ') || raw.startsWith(u'\t');
        const QString line = raw.trimmed();
        if (indented) {
            if (block.isEmpty())
                return fail(n + 1, QStringLiteral("indented line outside a block"));
            if (line.startsWith(QLatin1String("- "))) {
                const QString item = unquote(line.mid(2));
                if (block == QLatin1String("names"))
                    yaml.names.insert(listIndex++, item);
                else if (isSplitKey(block))
                    yaml.splits[block].append(item);
                continue; // items of other keys (flip_idx, download lists) are not ours to read
            }
            const qsizetype colon = line.indexOf(u':');
            if (block != QLatin1String("names") && !isSplitKey(block))
                continue; // nested maps of keys we do not read
            if (block != QLatin1String("names") || colon < 0)
                return fail(n + 1, QStringLiteral("cannot read '%1'").arg(line));
            bool ok = false;
            const int index = line.left(colon).trimmed().toInt(&ok);
            if (!ok)
                return fail(n + 1, QStringLiteral("class index '%1' is not an integer").arg(line.left(colon)));
            yaml.names.insert(index, unquote(line.mid(colon + 1)));
            continue;
        }
        const qsizetype colon = line.indexOf(u':');
        if (colon < 0)
            return fail(n + 1, QStringLiteral("expected 'key: value', got '%1'").arg(line));
        const QString key = line.left(colon).trimmed();
        const QString value = line.mid(colon + 1).trimmed();
        block.clear();
        listIndex = 0;
        if (value.isEmpty()) {
            block = key;
            continue;
        }
        if (key == QLatin1String("names")) {
            if (value.startsWith(u'[')) {
                const QStringList names = flowList(value);
                for (int i = 0; i < names.size(); ++i)
                    yaml.names.insert(i, names[i]);
            } else if (value.startsWith(u'{')) {
                for (const QString &entry : flowList(value)) {
                    const qsizetype c = entry.indexOf(u':');
                    bool ok = false;
                    const int index = entry.left(c).trimmed().toInt(&ok);
                    if (c < 0 || !ok)
                        return fail(n + 1, QStringLiteral("cannot read names entry '%1'").arg(entry));
                    yaml.names.insert(index, unquote(entry.mid(c + 1)));
                }
            } else {
                return fail(n + 1, QStringLiteral("names must be a map or a list"));
            }
        } else if (key == QLatin1String("nc")) {
            bool ok = false;
            yaml.nc = value.toInt(&ok);
            if (!ok)
                return fail(n + 1, QStringLiteral("nc '%1' is not an integer").arg(value));
        } else if (key == QLatin1String("path")) {
            yaml.path = unquote(value);
        } else if (isSplitKey(key)) {
            yaml.splits[key] = value.startsWith(u'[') ? flowList(value) : QStringList{unquote(value)};
        } else if (key == QLatin1String("kpt_shape")) {
            yaml.kptShape = value;
        }
    }
    if (yaml.names.isEmpty())
        return fail(lines.size(), QStringLiteral("no class names"));
    if (yaml.nc >= 0 && yaml.nc != yaml.names.size())
        return fail(lines.size(), QStringLiteral("nc is %1 but %2 names are given").arg(yaml.nc).arg(yaml.names.size()));
    return yaml;
}

} // namespace markerlabel
