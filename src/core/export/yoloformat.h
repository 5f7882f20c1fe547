#pragma once

#include "domain/keywords.h"
#include "domain/types.h"

#include <QMap>
#include <QSize>
#include <QString>
#include <QStringList>

#include <array>
#include <optional>

namespace markerlabel {

enum class YoloFormat { Detect, Obb, Pose };
constexpr std::array<std::pair<YoloFormat, const char *>, 3> keywordTable(YoloFormat)
{
    return {{{YoloFormat::Detect, "detect"}, {YoloFormat::Obb, "obb"}, {YoloFormat::Pose, "pose"}}};
}
QString keyword(YoloFormat format);
std::optional<YoloFormat> yoloFormatFromString(const QString &text);

// One label line as Ultralytics reads it: class, then normalised coordinates.
struct YoloLabel {
    int classIndex = 0;
    Corners corners{};      // image pixels; for detect lines the box corners
    double confidence = -1; // a prediction line's last column; -1 on a label line
};

// Label: a dataset's label file (5, 9 or 17 columns, inside the image, with an area).
// Prediction: `yolo predict save_txt=True save_conf=True` output, the same with the confidence
// appended (6, 10 or 18 columns); a predicted box may reach past the border (to -0.5 … 1.5)
// and pose keypoints carry a confidence where labels have a visibility.
enum class YoloLine { Label, Prediction };

// The one reader and the one writer of the YOLO label line and data.yaml formats.
class YoloFormatIo
{
public:
    // detect: "cls cx cy w h"; obb: "cls x1 y1 .. x4 y4"; pose: "cls cx cy w h x1 y1 2 .. x4 y4 2".
    // Normalised by the image size, clamped to [0, 1], 6 decimals.
    static QString formatLine(YoloFormat format, int classIndex, const Corners &corners,
                              QSize imageSize);
    // Parses one line of any of the three formats (told apart by the column count).
    // Returns nullopt and sets *error.
    static std::optional<YoloLabel> parseLine(const QString &line, QSize imageSize, QString *error,
                                              YoloFormat *format = nullptr,
                                              YoloLine kind = YoloLine::Label);
    static int columns(YoloFormat format);

    // The non-empty lines of a label or prediction file, whitespace simplified, with their
    // 1-based line numbers; nullopt with the reason when it cannot be read.
    struct TextLine {
        int number = 0;
        QString text;
    };
    static std::optional<QList<TextLine>> readTextLines(const QString &path, QString *error);

    struct DataYaml {
        QString path;
        QMap<QString, QStringList> splits; // "train"/"val"/"test" -> folders or list files
        QMap<int, QString> names;
        int nc = -1;
        QString kptShape;
    };
    static QString writeDataYaml(const DataYaml &yaml, const QStringList &headerComments);
    // Reads the subset of YAML that data.yaml files use: scalars, `names` as a map or a list
    // (block or flow style), split entries as a string or a list. Errors name the line.
    static std::optional<DataYaml> readDataYaml(const QString &text, QString *error);
};

} // namespace markerlabel
