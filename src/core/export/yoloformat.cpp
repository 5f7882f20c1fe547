#include "export/yoloformat.h"
#include "files/regularfile.h"

#include <QFile>

#include <yaml-cpp/yaml.h>

#include <QRegularExpression>

#include <algorithm>

namespace markerlabel {

QString keyword(YoloFormat format)
{
    return keywordOf(format);
}

std::optional<YoloFormat> yoloFormatFromString(const QString &text)
{
    return fromKeyword<YoloFormat>(text);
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
QString number(double v)
{
    return QString::number(std::clamp(v, 0.0, 1.0), 'f', 6);
}
} // namespace

QString YoloFormatIo::formatLine(YoloFormat format, int classIndex, const Corners &corners,
                                 QSize size)
{
    const double w = size.width(), h = size.height();
    QStringList parts{QString::number(classIndex)};
    if (format == YoloFormat::Detect) {
        const QRectF box = boundingBox(corners).intersected(QRectF(0, 0, w, h));
        // A box below the 6-decimal resolution is written at that resolution, not as zero.
        parts << number(box.center().x() / w) << number(box.center().y() / h)
              << number(box.width() > 0 ? std::max(box.width() / w, 1e-6) : 0.0)
              << number(box.height() > 0 ? std::max(box.height() / h, 1e-6) : 0.0);
        return parts.join(u' ');
    }
    // Corners as written (clamped, 6 decimals); a pose box is derived from exactly these, so
    // reading the line back and writing it again gives the same text.
    std::array<QPointF, 4> n;
    for (int i = 0; i < 4; ++i)
        n[i] =
            QPointF(number(corners[i].x() / w).toDouble(), number(corners[i].y() / h).toDouble());
    // Corners closer than the resolution would round onto one line: keep them 1e-6 apart.
    auto keepApart = [&](auto coordinate, auto set, double scale) {
        const auto [lo, hi] =
            std::minmax_element(n.cbegin(), n.cend(), [&](const QPointF &a, const QPointF &b) {
                return coordinate(a) < coordinate(b);
            });
        double rawLo = 1e300, rawHi = -1e300;
        int hiIndex = 0, loIndex = 0;
        for (int i = 0; i < 4; ++i) {
            const double v = std::clamp(coordinate(corners[i]) / scale, 0.0, 1.0);
            if (v > rawHi) {
                rawHi = v;
                hiIndex = i;
            }
            if (v < rawLo) {
                rawLo = v;
                loIndex = i;
            }
        }
        if (coordinate(*lo) == coordinate(*hi) && rawHi > rawLo) {
            if (coordinate(n[hiIndex]) < 1.0)
                set(n[hiIndex], number(coordinate(n[hiIndex]) + 1e-6).toDouble());
            else
                set(n[loIndex], number(coordinate(n[loIndex]) - 1e-6).toDouble());
        }
    };
    keepApart([](const QPointF &p) { return p.x(); }, [](QPointF &p, double v) { p.setX(v); }, w);
    keepApart([](const QPointF &p) { return p.y(); }, [](QPointF &p, double v) { p.setY(v); }, h);
    if (format == YoloFormat::Pose) {
        const QRectF box = boundingBox(n);
        parts << number(box.center().x()) << number(box.center().y()) << number(box.width())
              << number(box.height());
    }
    for (const QPointF &p : n) {
        parts << number(p.x()) << number(p.y());
        if (format == YoloFormat::Pose)
            parts << QStringLiteral("2"); // visible
    }
    return parts.join(u' ');
}

namespace {
std::optional<YoloFormat> formatOfColumns(qsizetype columns)
{
    for (YoloFormat f : {YoloFormat::Detect, YoloFormat::Obb, YoloFormat::Pose})
        if (YoloFormatIo::columns(f) == columns)
            return f;
    return std::nullopt;
}

// The value at column `i` (1-based after the class) is a pose keypoint's third value.
bool isKeypointThird(YoloFormat format, qsizetype i)
{
    return format == YoloFormat::Pose && i >= 5 && (i - 5) % 3 == 2;
}
} // namespace

std::optional<YoloLabel> YoloFormatIo::parseLine(const QString &line, QSize size, QString *error,
                                                 YoloFormat *format, YoloLine kind)
{
    auto fail = [&](const QString &message) -> std::optional<YoloLabel> {
        if (error)
            *error = message;
        return std::nullopt;
    };
    const bool prediction = kind == YoloLine::Prediction;
    QStringList parts = line.simplified().split(u' ', Qt::SkipEmptyParts);
    const std::optional<YoloFormat> shape = formatOfColumns(parts.size() - (prediction ? 1 : 0));
    if (!shape)
        return fail(
            prediction
                ? QStringLiteral("%1 columns; expected 'cls cx cy w h conf' (6), OBB (10) or pose "
                                 "(18) with conf")
                      .arg(parts.size())
                : QStringLiteral("%1 columns (detect has 5, obb 9, pose 17)").arg(parts.size()));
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
        v << x;
    }
    if (prediction) {
        label.confidence = v.takeLast();
        if (label.confidence < 0 || label.confidence > 1)
            return fail(QStringLiteral("confidence %1 is outside [0, 1]").arg(parts.last()));
        parts.removeLast();
    }
    for (qsizetype i = 0; i < v.size(); ++i) {
        const double x = v[i];
        if (!isKeypointThird(*shape, i + 1)) {
            if (prediction && (x < -0.5 || x > 1.5))
                return fail(QStringLiteral("coordinate %1 is not normalised").arg(parts[i + 1]));
            if (!prediction && (x < -0.01 || x > 1.01))
                return fail(QStringLiteral("value %1 is outside [0, 1]").arg(parts[i + 1]));
        } else if (prediction ? (x < 0 || x > 1) : (x != 0 && x != 1 && x != 2)) {
            return fail(
                prediction
                    ? QStringLiteral("keypoint confidence %1 is outside [0, 1]").arg(parts[i + 1])
                    : QStringLiteral("keypoint visibility %1 is not 0, 1 or 2").arg(parts[i + 1]));
        }
    }
    const double w = size.width(), h = size.height();
    if (*shape == YoloFormat::Obb) {
        for (int i = 0; i < 4; ++i)
            label.corners[i] = QPointF(v[i * 2] * w, v[i * 2 + 1] * h);
    } else if (*shape == YoloFormat::Pose && !prediction) {
        for (int i = 0; i < 4; ++i)
            label.corners[i] = QPointF(v[4 + i * 3] * w, v[4 + i * 3 + 1] * h);
    } else { // detect, and a predicted pose's box (its keypoints are the model's guess)
        const QRectF box(QPointF((v[0] - v[2] / 2) * w, (v[1] - v[3] / 2) * h),
                         QSizeF(v[2] * w, v[3] * h));
        label.corners = {box.topLeft(), box.topRight(), box.bottomRight(), box.bottomLeft()};
    }
    // A box without area inside the image labels nothing; written back it would be "0 0 0 0 0".
    const QRectF extent = boundingBox(label.corners).intersected(QRectF(0, 0, w, h));
    if (!prediction && (!(extent.width() > 0) || !(extent.height() > 0)))
        return fail(QStringLiteral("the box has zero width or height inside the image"));
    if (format)
        *format = *shape;
    return label;
}

std::optional<QList<YoloFormatIo::TextLine>> YoloFormatIo::readTextLines(const QString &path,
                                                                         QString *error)
{
    QFile file;
    QString problem;
    if (!openRegularFile(path, file, &problem)) {
        if (error)
            *error = problem;
        return std::nullopt;
    }
    QList<TextLine> lines;
    int number = 0;
    for (const QByteArray &raw : file.readAll().split('\n')) {
        ++number;
        const QString text = QString::fromUtf8(raw).simplified();
        if (!text.isEmpty())
            lines.append({number, text});
    }
    return lines;
}

QString YoloFormatIo::writeDataYaml(const DataYaml &yaml, const QStringList &headerComments)
{
    QStringList lines;
    for (const QString &c : headerComments)
        lines << QStringLiteral("# ") + c;
    // Plain ASCII in single quotes; anything else double-quoted with escapes, so a YAML reader
    // gives back exactly this text (YAML folds line breaks, also U+0085 and U+2028, in quotes).
    auto quoted = [](QString s) {
        const bool plain = std::all_of(s.cbegin(), s.cend(), [](QChar c) {
            return c.unicode() >= 0x20 && c.unicode() < 0x7f;
        });
        if (plain)
            return u'\'' + s.replace(u'\'', QStringLiteral("''")) + u'\'';
        QString out = QStringLiteral("\"");
        const QList<uint> points = s.toUcs4();
        for (const uint c : points) {
            if (c == '"' || c == '\\')
                out += u'\\' + QChar(c);
            else if (c >= 0x20 && c < 0x7f)
                out += QChar(c);
            else if (c <= 0xffff)
                out += QStringLiteral("\\u%1").arg(c, 4, 16, QChar(u'0'));
            else
                out += QStringLiteral("\\U%1").arg(c, 8, 16, QChar(u'0'));
        }
        return out + u'"';
    };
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
        lines << QStringLiteral(
            "flip_idx: [1, 0, 3, 2]"); // a mirrored marker swaps TL/TR and BR/BL
    }
    return lines.join(u'\n') + u'\n';
}

namespace {
bool isSplitKey(const QString &key)
{
    return key == QLatin1String("train") || key == QLatin1String("val") ||
           key == QLatin1String("test");
}

QString text(const YAML::Node &node)
{
    return QString::fromStdString(node.Scalar());
}
int lineOf(const YAML::Node &node)
{
    return node.Mark().line + 1;
}

// yaml-cpp parses nested collections recursively: refuse nesting no data.yaml needs before it
// could exhaust the stack.
bool tooDeep(const QString &input)
{
    // Quotes are judged loosely here, so a stray apostrophe cannot hide unbounded nesting.
    if (input.count(u'[') + input.count(u'{') > 10000)
        return true;
    int depth = 0;
    bool inSingle = false, inDouble = false, escaped = false;
    for (const QChar c : input) { // brackets inside quotes are text
        if (inDouble) {
            inDouble = escaped || c != u'"';
            escaped = !escaped && c == u'\\';
            continue;
        }
        if (c == u'\'')
            inSingle = !inSingle;
        else if (inSingle)
            continue;
        else if (c == u'"')
            inDouble = true;
        else if (c == u'[' || c == u'{')
            ++depth;
        else if (c == u']' || c == u'}')
            --depth;
        if (depth > 64)
            return true;
    }
    for (const QStringView line : QStringView(input).split(u'\n')) {
        qsizetype indent = 0;
        while (indent < line.size() && (line[indent] == u' ' || line[indent] == u'-'))
            ++indent;
        if (indent > 256)
            return true;
    }
    return false;
}
} // namespace

namespace {
// Where a data.yaml is wrong, and how.
struct YamlProblem {
    int line = 1;
    QString message;
};

// `names:` as a list or as a map of index to name.
std::optional<YamlProblem> readNames(const YAML::Node &value, QMap<int, QString> *names)
{
    if (value.IsSequence()) {
        int index = 0;
        for (const YAML::Node &name : value) {
            if (!name.IsScalar())
                return YamlProblem{lineOf(name),
                                   QStringLiteral("a class name must be a plain value")};
            names->insert(index++, text(name));
        }
        return std::nullopt;
    }
    if (!value.IsMap())
        return YamlProblem{lineOf(value), QStringLiteral("names must be a map or a list")};
    for (auto n = value.begin(); n != value.end(); ++n) {
        bool ok = false;
        const int index = n->first.IsScalar() ? text(n->first).toInt(&ok) : 0;
        if (!ok)
            return YamlProblem{
                lineOf(n->first),
                QStringLiteral("class index '%1' is not an integer")
                    .arg(n->first.IsScalar() ? text(n->first) : QStringLiteral("?"))};
        if (!n->second.IsScalar())
            return YamlProblem{lineOf(n->second),
                               QStringLiteral("a class name must be a plain value")};
        names->insert(index, text(n->second));
    }
    return std::nullopt;
}

// A split: a folder, a list file, or a list of them; empty means no such split.
std::optional<YamlProblem> readSplit(const QString &key, const YAML::Node &value,
                                     QMap<QString, QStringList> *splits)
{
    QStringList folders;
    if (value.IsScalar()) {
        folders << text(value);
    } else if (value.IsSequence()) {
        for (const YAML::Node &entry : value)
            if (entry.IsScalar())
                folders << text(entry);
    } else if (!value.IsNull()) {
        return YamlProblem{
            lineOf(value),
            QStringLiteral("%1 must be a folder, a list file or a list of them").arg(key)};
    }
    if (!value.IsNull())
        (*splits)[key] = folders;
    return std::nullopt;
}

// Kept only as whole numbers: it is written back as it is.
QString kptShapeOf(const YAML::Node &value)
{
    QStringList numbers;
    for (const YAML::Node &n : value) {
        bool isInt = false;
        numbers << QString::number(n.IsScalar() ? text(n).toInt(&isInt) : 0);
        if (!isInt)
            return {};
    }
    return u'[' + numbers.join(QStringLiteral(", ")) + u']';
}

// One top-level key of a data.yaml into `yaml`. Other keys (download:, roboflow:, flip_idx, ...)
// are not ours to read.
std::optional<YamlProblem> readKey(const QString &key, const YAML::Node &value,
                                   YoloFormatIo::DataYaml *yaml)
{
    if (key == QLatin1String("names"))
        return readNames(value, &yaml->names);
    if (isSplitKey(key))
        return readSplit(key, value, &yaml->splits);
    if (key == QLatin1String("nc")) {
        bool ok = false;
        yaml->nc = value.IsScalar() ? text(value).toInt(&ok) : -1;
        if (!ok)
            return YamlProblem{lineOf(value), QStringLiteral("nc '%1' is not an integer")
                                                  .arg(value.IsScalar() ? text(value) : QString())};
    } else if (key == QLatin1String("path") && value.IsScalar()) {
        yaml->path = text(value);
    } else if (key == QLatin1String("kpt_shape") && value.IsSequence()) {
        yaml->kptShape = kptShapeOf(value);
    }
    return std::nullopt;
}
} // namespace

std::optional<YoloFormatIo::DataYaml> YoloFormatIo::readDataYaml(const QString &input,
                                                                 QString *error)
{
    DataYaml yaml;
    auto fail = [&](int line, const QString &message) -> std::optional<DataYaml> {
        if (error)
            *error = QStringLiteral("line %1: %2").arg(line).arg(message);
        return std::nullopt;
    };
    if (tooDeep(input))
        return fail(1, QStringLiteral("nested too deeply for a data.yaml"));
    YAML::Node root;
    try {
        root = YAML::Load(input.toStdString());
    } catch (const YAML::Exception &e) {
        return fail(e.mark.line + 1, QString::fromStdString(e.msg));
    }
    const int lastLine = int(input.count(u'\n')) + 1;
    if (!root.IsMap())
        return fail(1, QStringLiteral("expected 'key: value' lines (a map), not %1")
                           .arg(root.IsNull() ? QStringLiteral("an empty file")
                                              : QStringLiteral("a single value or a list")));
    try {
        for (auto it = root.begin(); it != root.end(); ++it)
            if (it->first.IsScalar())
                if (const auto problem = readKey(text(it->first), it->second, &yaml))
                    return fail(problem->line, problem->message);
    } catch (const YAML::Exception &e) {
        return fail(e.mark.line + 1, QString::fromStdString(e.msg));
    }
    if (yaml.names.isEmpty())
        return fail(lastLine, QStringLiteral("no class names"));
    if (yaml.nc >= 0 && yaml.nc != yaml.names.size())
        return fail(
            lastLine,
            QStringLiteral("nc is %1 but %2 names are given").arg(yaml.nc).arg(yaml.names.size()));
    return yaml;
}

} // namespace markerlabel
