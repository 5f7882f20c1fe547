#include "clicommon.h"
#include "progressprinter.h"

#include "demo/demogenerator.h"

namespace markerlabel::cli {

int runDemo(const QStringList &args)
{
    QCommandLineParser parser;
    parser.addPositionalArgument(QStringLiteral("DIR"),
                                 QStringLiteral("Folder to write the demo set into."));
    const QCommandLineOption seed(QStringLiteral("seed"),
                                  QStringLiteral("Random seed (default 1)."), QStringLiteral("N"),
                                  QStringLiteral("1"));
    const QCommandLineOption backgrounds(
        QStringLiteral("backgrounds"),
        QStringLiteral(
            "Render camera-like evaluation frames over the photographs in FOLDER (repeatable), "
            "e.g. /usr/share/doc/opencv-doc/examples/data."),
        QStringLiteral("FOLDER"));
    const QCommandLineOption count(QStringLiteral("frames"),
                                   QStringLiteral("Stills in the camera-like set (default 120)."),
                                   QStringLiteral("N"), QStringLiteral("120"));
    parser.addOption(seed);
    parser.addOption(backgrounds);
    parser.addOption(count);
    if (int code = parse(
            parser, QStringLiteral("demo"),
            QStringLiteral("Render a deterministic synthetic RCLL marker set with ground truth."),
            args);
        code >= 0)
        return code;
    if (parser.positionalArguments().size() != 1)
        return usageError(QStringLiteral("demo"), QStringLiteral("give exactly one DIR"));
    bool ok = false;
    const quint64 seedValue = parser.value(seed).toULongLong(&ok);
    if (!ok)
        return usageError(QStringLiteral("demo"),
                          QStringLiteral("--seed takes a non-negative integer"));
    const int frameCount = parser.value(count).toInt(&ok);
    if (!ok || frameCount < 0 || frameCount > 100000)
        return usageError(QStringLiteral("demo"),
                          QStringLiteral("--frames takes a count from 0 to 100000"));
    const QString dir = parser.positionalArguments().first();
    ProgressPrinter progress(QStringLiteral("demo"));
    auto report = [&](int done, int total) { progress.update(done, total); };
    QString error;
    QList<DemoFrame> frames;
    if (parser.isSet(backgrounds)) {
        CameraSetOptions options;
        options.seed = seedValue;
        options.frames = frameCount;
        for (const QString &folder : parser.values(backgrounds)) {
            const QStringList photos = DemoGenerator::backgroundPhotos(folder);
            if (photos.isEmpty()) {
                printErr(QStringLiteral(
                             "markerlabel-cli demo: %1 holds no photograph to use as a background "
                             "(JPEG or PNG, at least 320x320)")
                             .arg(folder));
                return kInputsFailed;
            }
            options.backgrounds << photos;
        }
        frames = DemoGenerator::generateCameraSet(dir, options, &error, report);
    } else {
        DemoOptions options;
        options.seed = seedValue;
        frames = DemoGenerator::generate(dir, options, &error, report);
    }
    progress.finish();
    if (frames.isEmpty()) {
        printErr(QStringLiteral("markerlabel-cli demo: %1").arg(error));
        return kInputsFailed;
    }
    printOut(
        QStringLiteral("wrote %1 frames and ground_truth.json to %2").arg(frames.size()).arg(dir));
    return kOk;
}

} // namespace markerlabel::cli
