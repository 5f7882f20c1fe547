#include "export/yoloformat.h"

#include <QTest>

using namespace markerlabel;

namespace {
const Corners kQuad{QPointF(100, 50), QPointF(300, 60), QPointF(290, 250), QPointF(90, 240)};
}

class TestYoloFormat : public QObject
{
    Q_OBJECT
private slots:
    void formatLine_data()
    {
        QTest::addColumn<int>("format");
        QTest::addColumn<QString>("expected");
        QTest::newRow("detect") << int(YoloFormat::Detect)
                                << "3 0.487500 0.375000 0.525000 0.500000";
        QTest::newRow("obb")
            << int(YoloFormat::Obb)
            << "3 0.250000 0.125000 0.750000 0.150000 0.725000 0.625000 0.225000 0.600000";
        QTest::newRow("pose")
            << int(YoloFormat::Pose)
            << "3 0.487500 0.375000 0.525000 0.500000 0.250000 0.125000 2 0.750000 0.150000 2 "
               "0.725000 0.625000 2 0.225000 0.600000 2";
    }
    void formatLine()
    {
        QFETCH(int, format);
        QFETCH(QString, expected);
        QCOMPARE(YoloFormatIo::formatLine(YoloFormat(format), 3, kQuad, QSize(400, 400)), expected);
        // and back
        QString error;
        YoloFormat parsedFormat;
        const std::optional<YoloLabel> back =
            YoloFormatIo::parseLine(expected, QSize(400, 400), &error, &parsedFormat);
        QVERIFY2(back, qPrintable(error));
        QCOMPARE(int(parsedFormat), format);
        QCOMPARE(back->classIndex, 3);
        if (YoloFormat(format) != YoloFormat::Detect)
            for (int i = 0; i < 4; ++i)
                QVERIFY(QLineF(back->corners[i], kQuad[i]).length() < 0.01);
        else
            QCOMPARE(boundingBox(back->corners), boundingBox(kQuad));
    }

    void coordinatesAreClamped()
    {
        const Corners outside{QPointF(-10, -5), QPointF(50, -5), QPointF(50, 30), QPointF(-10, 30)};
        QCOMPARE(YoloFormatIo::formatLine(YoloFormat::Obb, 0, outside, QSize(100, 100)),
                 QStringLiteral(
                     "0 0.000000 0.000000 0.500000 0.000000 0.500000 0.300000 0.000000 0.300000"));
        QCOMPARE(YoloFormatIo::formatLine(YoloFormat::Detect, 0, outside, QSize(100, 100)),
                 QStringLiteral("0 0.250000 0.150000 0.500000 0.300000"));
    }

    // Prediction lines (`yolo predict save_conf=True`): one reader with the label lines, the
    // confidence last, boxes allowed past the border, pose keypoints with a confidence.
    void predictionLines_data()
    {
        QTest::addColumn<QString>("line");
        QTest::addColumn<double>("confidence");
        QTest::addColumn<QRectF>("box"); // in a 100×100 image
        QTest::newRow("detect") << "2 0.5 0.5 0.2 0.4 0.87" << 0.87 << QRectF(40, 30, 20, 40);
        QTest::newRow("past the border")
            << "0 0.98 0.5 0.1 0.2 0.5" << 0.5 << QRectF(93, 40, 10, 20);
        QTest::newRow("obb") << "1 0.1 0.1 0.3 0.1 0.3 0.2 0.1 0.2 0.4" << 0.4
                             << QRectF(10, 10, 20, 10);
        QTest::newRow("pose")
            << "3 0.5 0.5 0.2 0.2 0.4 0.4 0.9 0.6 0.4 0.8 0.6 0.6 0.95 0.4 0.6 0.3 0.71" << 0.71
            << QRectF(40, 40, 20, 20);
    }
    void predictionLines()
    {
        QFETCH(QString, line);
        QFETCH(double, confidence);
        QFETCH(QRectF, box);
        QString error;
        const auto parsed =
            YoloFormatIo::parseLine(line, QSize(100, 100), &error, nullptr, YoloLine::Prediction);
        QVERIFY2(parsed, qPrintable(error));
        QCOMPARE(parsed->confidence, confidence);
        const QRectF got = boundingBox(parsed->corners);
        QVERIFY2(std::abs(got.x() - box.x()) < 1e-6 && std::abs(got.width() - box.width()) < 1e-6 &&
                     std::abs(got.y() - box.y()) < 1e-6 &&
                     std::abs(got.height() - box.height()) < 1e-6,
                 qPrintable(QStringLiteral("%1 %2 %3 %4")
                                .arg(got.x())
                                .arg(got.y())
                                .arg(got.width())
                                .arg(got.height())));
        // The same text is no label line: it has one column too many.
        QVERIFY(!YoloFormatIo::parseLine(line, QSize(100, 100), &error));
        QVERIFY2(error.contains("columns"), qPrintable(error));
    }

    void badPredictionLines_data()
    {
        QTest::addColumn<QString>("line");
        QTest::addColumn<QString>("messagePart");
        QTest::newRow("label line") << "0 0.5 0.5 0.1 0.1"
                                    << "5 columns";
        QTest::newRow("confidence") << "0 0.5 0.5 0.1 0.1 -0.1"
                                    << "confidence";
        QTest::newRow("pixels") << "0 50 50 10 10 0.9"
                                << "normalised";
        QTest::newRow("keypoint confidence")
            << "3 0.5 0.5 0.2 0.2 0.4 0.4 2 0.6 0.4 2 0.6 0.6 2 0.4 0.6 2 0.7"
            << "keypoint confidence";
    }
    void badPredictionLines()
    {
        QFETCH(QString, line);
        QFETCH(QString, messagePart);
        QString error;
        QVERIFY(
            !YoloFormatIo::parseLine(line, QSize(100, 100), &error, nullptr, YoloLine::Prediction));
        QVERIFY2(error.contains(messagePart), qPrintable(error));
    }

    // Enum words are defined once (keywordTable next to the enum) and read both ways.
    void keywordsRoundTrip()
    {
        for (YoloFormat f : {YoloFormat::Detect, YoloFormat::Obb, YoloFormat::Pose})
            QCOMPARE(fromKeyword<YoloFormat>(keywordOf(f)), f);
        QCOMPARE(keyword(YoloFormat::Obb), QStringLiteral("obb"));
        QCOMPARE(yoloFormatFromString("pose"), YoloFormat::Pose);
        QVERIFY(!fromKeyword<YoloFormat>("Detect")); // exact words only
        QCOMPARE(keywordList<YoloFormat>(), QStringLiteral("detect, obb or pose"));
    }

    void badLines_data()
    {
        QTest::addColumn<QString>("line");
        QTest::addColumn<QString>("messagePart");
        QTest::newRow("too few") << "1 0.5 0.5 0.2"
                                 << "4 columns";
        QTest::newRow("six columns") << "1 0.5 0.5 0.2 0.2 0.9"
                                     << "6 columns";
        QTest::newRow("class word") << "a 0.5 0.5 0.2 0.2"
                                    << "class 'a'";
        QTest::newRow("negative class") << "-1 0.5 0.5 0.2 0.2"
                                        << "class '-1'";
        QTest::newRow("not a number") << "1 0.5 x 0.2 0.2"
                                      << "'x' is not a number";
        QTest::newRow("out of range") << "1 0.5 1.5 0.2 0.2"
                                      << "outside";
        QTest::newRow("nan") << "1 0.5 nan 0.2 0.2"
                             << "not a number";
        QTest::newRow("zero-size box") << "0 0.5 0.5 0 0"
                                       << "zero width or height";
        QTest::newRow("zero-width box") << "0 0.5 0.5 0 0.2"
                                        << "zero width or height";
        QTest::newRow("box outside the image") << "0 1.005 0.5 0.004 0.2"
                                               << "zero width or height";
        QTest::newRow("obb on a line") << "0 0.1 0.1 0.1 0.2 0.1 0.3 0.1 0.4"
                                       << "zero width or height";
        QTest::newRow("pose visibility")
            << "1 0.5 0.5 0.2 0.2 0.1 0.1 2 0.2 0.1 2 0.2 0.2 2 0.1 0.2 5"
            << "visibility";
    }
    // A box below the 6-decimal resolution is written at the resolution, so it reads back.
    void tinyBoxesReadBack()
    {
        const QSize image(640, 480);
        const Corners tiny{QPointF(320, 240), QPointF(320.0001, 240), QPointF(320.0001, 240.0001),
                           QPointF(320, 240.0001)};
        for (YoloFormat format : {YoloFormat::Detect, YoloFormat::Obb, YoloFormat::Pose}) {
            const QString line = YoloFormatIo::formatLine(format, 3, tiny, image);
            QString error;
            const auto back = YoloFormatIo::parseLine(line, image, &error);
            QVERIFY2(back, qPrintable(line + ": " + error));
            QCOMPARE(YoloFormatIo::formatLine(format, 3, back->corners, image), line);
        }
    }
    void badLines()
    {
        QFETCH(QString, line);
        QFETCH(QString, messagePart);
        QString error;
        QVERIFY(!YoloFormatIo::parseLine(line, QSize(10, 10), &error));
        QVERIFY2(error.contains(messagePart), qPrintable(error));
    }

    void dataYamlRoundTrip()
    {
        YoloFormatIo::DataYaml yaml;
        yaml.path = "/data/it's here";
        yaml.splits = {{"train", {"images/train"}}, {"val", {"images/val"}}};
        yaml.names = {{0, "C-CS1-O"}, {1, "M-SS-I"}};
        yaml.kptShape = "[4, 3]";
        const QString text =
            YoloFormatIo::writeDataYaml(yaml, {"a comment", "yolo detect train data=x fliplr=0"});
        QVERIFY(text.startsWith("# a comment\n"));
        QVERIFY(text.contains("fliplr=0"));
        QVERIFY(text.contains("flip_idx: [1, 0, 3, 2]"));
        QString error;
        const auto back = YoloFormatIo::readDataYaml(text, &error);
        QVERIFY2(back, qPrintable(error));
        QCOMPARE(back->path, yaml.path);
        QCOMPARE(back->splits, yaml.splits);
        QCOMPARE(back->names, yaml.names);
        QCOMPARE(back->nc, 2);
    }

    void readsUltralyticsStyles_data()
    {
        QTest::addColumn<QString>("text");
        QTest::addColumn<int>("names");
        QTest::addColumn<QString>("firstName");
        QTest::newRow("block map") << "path: ../ds  # root\ntrain: images/train\nval: "
                                      "images/val\nnames:\n  0: person\n  1: bicycle\n"
                                   << 2 << "person";
        QTest::newRow("flow list")
            << "train: [a/train, b/train]\nval: v\nnc: 3\nnames: ['x', \"y\", z]\n"
            << 3 << "x";
        QTest::newRow("flow map") << "train: t\nval: v\nnames: {0: '101', 1: '102'}\n"
                                  << 2 << "101";
        QTest::newRow("block list") << "train: t\nval: v\nnames:\n  - C-CS1-O\n  - C-CS1-I\n"
                                    << 2 << "C-CS1-O";
        QTest::newRow("quoted commas") << "train: t\nnames: {0: 'a, b', 1: \"c, d\"}\n"
                                       << 2 << "a, b";
        QTest::newRow("other blocks ignored")
            << "train: t\ndownload:\n  - url\n  - x: y\nnames: [n]\n"
            << 1 << "n";
        // As the tools write them (abridged): Ultralytics' VOC.yaml, with a download script in a
        // block scalar and block lists of split folders.
        QTest::newRow("Ultralytics VOC.yaml") << R"(# Ultralytics YOLO, AGPL-3.0 license
# PASCAL VOC dataset http://host.robots.ox.ac.uk/pascal/VOC by University of Oxford
# Example usage: yolo train data=VOC.yaml

# Train/val/test sets as 1) dir: path/to/imgs, 2) file: path/to/imgs.txt, or 3) list: [path/to/imgs1, path/to/imgs2, ..]
path: ../datasets/VOC
train: # train images (relative to 'path')  16551 images
  - images/train2012
  - images/train2007
  - images/val2012
  - images/val2007
val: # val images (relative to 'path')  4952 images
  - images/test2007
test: # test images (optional)
  - images/test2007

# Classes
names:
  0: aeroplane
  1: bicycle
  2: bird

# Download script/URL (optional) ---------------------------------------------------------------------------------------
download: |
  import xml.etree.ElementTree as ET

  from tqdm import tqdm
  from ultralytics.utils.downloads import download
  from ultralytics.utils import TQDM

  def convert_label(path, lb_path, year, image_id):
      def convert_box(size, box):
          dw, dh = 1. / size[0], 1. / size[1]
          x, y, w, h = (box[0] + box[1]) / 2.0 - 1, (box[2] + box[3]) / 2.0 - 1, box[1] - box[0], box[3] - box[2]
          return x * dw, y * dh, w * dw, h * dh
      in_file = open(path / f'VOC{year}/Annotations/{image_id}.xml')
      names = list(yaml['names'].values())  # names list
      for obj in root.iter('object'):
          cls = obj.find('name').text
          if cls in names and int(obj.find('difficult').text) != 1:
              xmlbox = obj.find('bndbox')
              bb = convert_box((w, h), [float(xmlbox.find(x).text) for x in ('xmin', 'xmax', 'ymin', 'ymax')])
)" << 3 << "aeroplane";
        QTest::newRow("Ultralytics coco8.yaml")
            << "path: ../datasets/coco8 # dataset root dir\ntrain: images/train # train images "
               "(relative to 'path') 4 images\n"
               "val: images/val # val images (relative to 'path') 4 images\ntest: # test images "
               "(optional)\n\n"
               "# Classes\nnames:\n  0: person\n  1: bicycle\n\n# Download script/URL (optional)\n"
               "download: "
               "https://github.com/ultralytics/assets/releases/download/v0.0.0/coco8.zip\n"
            << 2 << "person";
        QTest::newRow("Roboflow export")
            << "train: ../train/images\nval: ../valid/images\ntest: ../test/images\n\nnc: 2\n"
               "names: ['C-CS1-I', 'C-CS1-O']\n\nroboflow:\n  workspace: rcll-team\n  project: "
               "markers\n"
               "  version: 4\n  license: CC BY 4.0\n  url: "
               "https://universe.roboflow.com/rcll-team/markers/dataset/4\n"
            << 2 << "C-CS1-I";
        QTest::newRow("CVAT Ultralytics YOLO export")
            << "names:\n  0: '101'\n  1: '102'\npath: .\ntrain: train.txt\nval: val.txt\n"
            << 2 << "101";
        QTest::newRow("quoted keys and anchors")
            << "\"train\": &t images/train\n'val': *t\nnames: {0: \"a: b\", 1: c}\n"
            << 2 << "a: b";
    }
    // Whatever the reader takes, the writer gives back: splits with several folders or none, names
    // with commas and quotes, unknown blocks dropped (found by fuzz_data_yaml).
    void writtenYamlReadsBackTheSame()
    {
        YoloFormatIo::DataYaml yaml;
        yaml.path = QStringLiteral("/data/it's here");
        yaml.splits.insert("train", {"images/train", "extra/train.txt"});
        yaml.splits.insert("val", {"images/val"});
        yaml.splits.insert("test", {});
        yaml.names = {
            {0, QStringLiteral("a, b")}, {1, QStringLiteral("it's")}, {2, QStringLiteral("x # y")}};
        QString error;
        const auto back =
            YoloFormatIo::readDataYaml(YoloFormatIo::writeDataYaml(yaml, {"header"}), &error);
        QVERIFY2(back, qPrintable(error));
        QCOMPARE(back->splits, yaml.splits);
        QCOMPARE(back->names, yaml.names);
        QCOMPARE(back->path, yaml.path);
        const auto odd = YoloFormatIo::readDataYaml("c:\n  - x\ntrain: t\nnames: [n]\n", &error);
        QVERIFY2(odd, qPrintable(error));
        QCOMPARE(odd->splits.keys(), QStringList{"train"});
    }

    void readsUltralyticsStyles()
    {
        QFETCH(QString, text);
        QFETCH(int, names);
        QFETCH(QString, firstName);
        QString error;
        const auto yaml = YoloFormatIo::readDataYaml(text, &error);
        QVERIFY2(yaml, qPrintable(error));
        QCOMPARE(yaml->names.size(), names);
        QCOMPARE(yaml->names.value(0), firstName);
        QVERIFY(yaml->splits.contains("train"));
    }

    void badYamlNamesTheLine_data()
    {
        QTest::addColumn<QString>("text");
        QTest::addColumn<QString>("messagePart");
        QTest::newRow("nc mismatch") << "train: t\nval: v\nnc: 3\nnames: [a, b]\n"
                                     << "nc is 3";
        QTest::newRow("no names") << "train: t\nval: v\n"
                                  << "no class names";
        QTest::newRow("garbage line") << "names: [a]\ntrain: 't'\n  bad: x\n"
                                      << "line 3";
        QTest::newRow("unclosed list") << "names: [a, b\ntrain: t\n"
                                       << "line";
        QTest::newRow("bad index") << "names:\n  zero: a\n"
                                   << "line 2";
    }
    void badYamlNamesTheLine()
    {
        QFETCH(QString, text);
        QFETCH(QString, messagePart);
        QString error;
        QVERIFY(!YoloFormatIo::readDataYaml(text, &error));
        QVERIFY2(error.contains(messagePart), qPrintable(error));
    }
};

QTEST_GUILESS_MAIN(TestYoloFormat)
#include "tst_yoloformat.moc"
