#include "export/datasetexporter.h"

#include "export/datasetvalidator.h"
#include "export/exportfolder.h"
#include "export/exportmanifest.h"
#include "export/framecheck.h"
#include "files/contenthash.h"
#include "files/outputfolder.h"

#include <QDateTime>
#include <QDir>
#include <QDirIterator>
#include <QFile>
#include <QFileInfo>
#include <QHash>
#include <QSet>

#include <algorithm>

namespace markerlabel {

namespace {
using namespace exportfolder;

// Writes one export's files into an OutputFolder and records each file's identity for the manifest.
class ExportWriter
{
public:
    ExportWriter(OutputFolder &folder, const ExportOptions &options)
        : m_folder(folder)
        , m_options(options)
    {}
    QString message;
    QList<ManifestFile> written;
    QList<ManifestImage> images;

    bool record(const QString &relative)
    {
        const EntryStat st = m_folder.stat(relative);
        written.append(ManifestFile{relative, true, false, st.size, st.mtimeNs});
        return true;
    }
    // The image as written is the one annotated: the source may be replaced between its check
    // and the copy (a same-size swap by rename). False with `changed` set when it was; the
    // written file is gone again then.
    bool image(const QString &source, const QString &relative, const QByteArray &annotatedHash,
               bool *changed)
    {
        *changed = false;
        bool ok = false;
        switch (m_options.link) {
        case LinkMode::Copy:
            ok = m_folder.copyFile(source, relative, &message);
            break;
        case LinkMode::Hardlink:
            ok = m_folder.hardlinkFile(source, relative, &message);
            break;
        case LinkMode::Symlink:
            ok = m_folder.symlinkFile(QFileInfo(source).canonicalFilePath(), relative, &message);
            break;
        }
        if (ok && m_options.link != LinkMode::Symlink && !annotatedHash.isEmpty()) {
            QString ignored;
            if (fileContentHash(m_folder.filePath(relative), &ignored) != annotatedHash) {
                *changed = true;
                return m_folder.removeFile(relative, &message);
            }
        }
        return ok && record(relative);
    }
    // Identical lines are written once; returns the number of lines written, or -1.
    int labels(const QString &relative, const QStringList &lines)
    {
        QStringList unique;
        QSet<QString> seen;
        for (const QString &line : lines)
            if (!seen.contains(line)) {
                seen.insert(line);
                unique << line;
            }
        const QByteArray bytes =
            unique.isEmpty() ? QByteArray() : (unique.join(u'\n') + u'\n').toUtf8();
        if (!m_folder.createFile(relative, bytes, &message))
            return -1;
        record(relative);
        return int(unique.size());
    }
    bool bytes(const QString &relative, const QByteArray &data)
    {
        return m_folder.createFile(relative, data, &message) && record(relative);
    }
    bool fixedFile(const QString &relative, const QByteArray &data)
    {
        return m_folder.replaceFile(relative, data, &message) && record(relative);
    }

private:
    OutputFolder &m_folder;
    const ExportOptions &m_options;
};

QList<AugmentLabel> toAugment(const QList<Label> &labels)
{
    QList<AugmentLabel> result;
    for (const Label &l : labels)
        result.append({l.classIndex, l.corners});
    return result;
}

QByteArray dataYamlOf(const ExportOptions &options, const ExportPlan &plan,
                      const OutputFolder &folder)
{
    YoloFormatIo::DataYaml yaml;
    // No `path:`: Ultralytics then reads the splits beside data.yaml, so the folder can be moved or
    // copied (a relative `path` would be taken relative to its datasets_dir, an absolute one would
    // keep pointing at the original).
    for (Split split : {Split::Train, Split::Val, Split::Test})
        if (plan.split.images[int(split)] > 0)
            yaml.splits.insert(keyword(split), {QStringLiteral("images/") + keyword(split)});
    for (const MarkerClass &c : plan.markers.classes())
        yaml.names.insert(c.classIndex, c.name);
    if (options.format == YoloFormat::Pose)
        yaml.kptShape = QStringLiteral("[4, 3]");
    const QString task = options.format == YoloFormat::Detect ? QStringLiteral("detect")
                         : options.format == YoloFormat::Obb  ? QStringLiteral("obb")
                                                              : QStringLiteral("pose");
    const QStringList header{
        QStringLiteral("Written by MarkerLabel %1 from %2.")
            .arg(QStringLiteral(MARKERLABEL_VERSION), plan.projectFile),
        QStringLiteral(
            "Train with left-right flips off (a mirrored ArUco marker is another marker):"),
        QStringLiteral("  yolo %1 train data=%2 fliplr=0")
            .arg(task, folder.filePath(QStringLiteral("data.yaml"))),
    };
    return YoloFormatIo::writeDataYaml(yaml, header).toUtf8();
}

// One write of a planned export, step by step: the folder checked and prepared, the original
// images with their labels, the augmented and blur-synthesised variants, the dataset's
// description (data.yaml, classes.txt, the manifest), then validation.
class WriteRun
{
public:
    WriteRun(const ExportOptions &options, const ExportPlan &plan, ExportSummary &summary,
             QString *error, const DatasetExporter::Progress &progress)
        : m_options(options)
        , m_plan(plan)
        , m_s(summary)
        , m_error(error)
        , m_progress(progress)
        , m_writer(m_folder, options)
        , m_augmenter(options.augmentOptions)
    {}

    bool run()
    {
        m_s = ExportSummary();
        if (m_plan.items.isEmpty())
            return failed(QStringLiteral("nothing to export: no frame qualifies (%1)")
                              .arg(DatasetExporter::summaryText(m_plan)));
        if (!prepare() || !writeOriginals() || !writeVariants() || !writeDescription())
            return false;
        if (m_s.cancelled)
            return failed(QStringLiteral(
                "export cancelled; the folder holds a partial dataset listed in its manifest"));
        return validate();
    }

private:
    bool failed(const QString &text)
    {
        if (m_error)
            *m_error = text;
        m_s.problems << text;
        return false;
    }

    // Counts one unit of work; false once the caller cancelled.
    bool tick()
    {
        ++m_done;
        if (m_progress && !m_progress(m_done, m_total)) {
            m_s.cancelled = true;
            return false;
        }
        return true;
    }

    bool prepare()
    {
        QString message;
        if (!m_folder.open(m_options.outDir, &message)) // locked until the run ends
            return failed(message);
        int inside = 0;
        if (const QString first = protectedInside(m_folder, m_plan, &inside); !first.isEmpty())
            return failed(
                QStringLiteral("%1 holds files this project reads (%2%3); an export there could "
                               "remove or overwrite them. Export into another folder")
                    .arg(m_folder.path(), first,
                         inside > 1 ? QStringLiteral(" and %1 more").arg(inside - 1) : QString()));
        FolderState state;
        if (!inspectFolder(m_folder, m_options, &state, &message))
            return failed(message);
        m_names = chooseNames(m_folder, m_options, m_plan, state, &m_s.renamed);
        QStringList planned{QStringLiteral("data.yaml"), QStringLiteral("classes.txt")};
        for (qsizetype i = 0; i < m_plan.items.size(); ++i)
            planned << filesOf(m_options, m_plan.items[i], m_names[i]);
        if (!prepareOutput(m_folder, m_options, m_plan, state, planned, m_startedNs, &message))
            return failed(message);
        m_s.kept = state.kept;
        for (qsizetype i = 0; i < m_plan.items.size(); ++i)
            if (m_plan.items[i].split == Split::Train && !m_plan.items[i].labels.isEmpty())
                m_trainLabelled << i;
        m_total = int(m_plan.items.size() +
                      m_trainLabelled.size() * (m_options.augment + m_options.blurSynthesis));
        return true;
    }

    bool writeOriginals()
    {
        QSet<qint64> skippedFrames;
        for (qsizetype i = 0; i < m_plan.items.size(); ++i) {
            const ExportItem &item = m_plan.items[i];
            // Only the header is read: a full decode would cost more than the copy.
            if (const QString why = imageNoLongerMatches(item.frame, item.source); !why.isEmpty()) {
                m_s.skipped << QStringLiteral("%1: %2; left out").arg(item.source, why);
                skippedFrames.insert(item.frame.id);
                if (!tick())
                    break;
                continue;
            }
            const QStringList files = filesOf(m_options, item, m_names[i]);
            bool changed = false;
            if (!m_writer.image(item.source, files[0],
                                item.frame.file.known() ? item.frame.file.hash : QByteArray(),
                                &changed))
                return failed(m_writer.message);
            if (changed) {
                m_s.skipped << QStringLiteral("%1: image changed while it was exported; left out")
                                   .arg(item.source);
                skippedFrames.insert(item.frame.id);
                if (!tick())
                    break;
                continue;
            }
            // Variants are made from the copy just checked, not from a source that may change.
            m_exported.insert(item.frame.id, m_folder.filePath(files[0]));
            QStringList lines;
            for (const Label &l : item.labels)
                lines << YoloFormatIo::formatLine(m_options.format, l.classIndex, l.corners,
                                                  QSize(item.frame.width, item.frame.height));
            const int labelsWritten = m_writer.labels(files[1], lines);
            if (labelsWritten < 0)
                return failed(m_writer.message);
            ++m_s.images;
            m_s.labels += labelsWritten;
            m_s.backgrounds += item.labels.isEmpty() ? 1 : 0;
            m_writer.images.append({files[0], item.frame.displayName, keyword(item.split), {}});
            if (item.frame.split != keyword(item.split))
                m_s.newSplits.insert(item.frame.id, keyword(item.split));
            if (!tick())
                break;
        }
        m_trainLabelled.removeIf(
            [&](qsizetype i) { return skippedFrames.contains(m_plan.items[i].frame.id); });
        return true;
    }

    bool writeVariant(qsizetype i, const AugmentedImage &image, const QString &tag)
    {
        const QString stem = QStringLiteral("%1_%2").arg(m_names[i], tag);
        const QString imageRel = QStringLiteral("images/train/%1.jpg").arg(stem);
        if (!m_writer.bytes(imageRel, image.jpeg))
            return failed(m_writer.message);
        QStringList lines;
        for (const AugmentLabel &l : image.labels)
            lines << YoloFormatIo::formatLine(m_options.format, l.classIndex, l.corners,
                                              image.size);
        if (m_writer.labels(QStringLiteral("labels/train/%1.txt").arg(stem), lines) < 0)
            return failed(m_writer.message);
        m_writer.images.append({imageRel, m_plan.items[i].frame.displayName,
                                QStringLiteral("train"), image.description});
        return true;
    }

    QString exported(const ExportItem &item) const
    {
        return m_exported.value(item.frame.id, item.source);
    }

    // Augmented and blur-synthesised variants of labelled training images.
    bool writeVariants()
    {
        QString message;
        for (qsizetype t = 0; t < m_trainLabelled.size() && !m_s.cancelled; ++t) {
            const qsizetype i = m_trainLabelled[t];
            const ExportItem &item = m_plan.items[i];
            for (int k = 0; k < m_options.augment && !m_s.cancelled; ++k) {
                const quint64 key = DatasetExporter::seededKey(
                    m_options.split.seed + quint64(k) * 7919, item.frame.id);
                const ExportItem *other = partnerOf(t, key);
                const std::optional<AugmentedImage> image = m_augmenter.augment(
                    exported(item), toAugment(item.labels), other ? exported(*other) : QString(),
                    other ? toAugment(other->labels) : QList<AugmentLabel>(), key, &message);
                if (!image) { // this image could not be augmented; the others still are
                    m_s.skipped
                        << QStringLiteral("%1: no augmented variant: %2").arg(item.source, message);
                    tick();
                    continue;
                }
                if (!writeVariant(i, *image, QStringLiteral("aug%1").arg(k + 1)))
                    return false;
                ++m_s.augmented;
                tick();
            }
            for (int k = 0; k < m_options.blurSynthesis && !m_s.cancelled; ++k) {
                if (item.frame.sharpness < m_options.sharpFrame) {
                    tick();
                    continue; // already blurred: more would not give a known-good hard example
                }
                const std::optional<AugmentedImage> image = m_augmenter.blurSynthesis(
                    exported(item), toAugment(item.labels),
                    DatasetExporter::seededKey(m_options.split.seed + 104729 + quint64(k),
                                               item.frame.id),
                    &message);
                if (!image) {
                    m_s.skipped << QStringLiteral("%1: no blur-synthesised variant: %2")
                                       .arg(item.source, message);
                    tick();
                    continue;
                }
                if (!writeVariant(i, *image, QStringLiteral("blur%1").arg(k + 1)))
                    return false;
                ++m_s.blurred;
                tick();
            }
        }
        return true;
    }

    // The other labelled training image an augmentation mixes in (mosaic, copy-paste).
    const ExportItem *partnerOf(qsizetype t, quint64 key) const
    {
        const qsizetype n = m_trainLabelled.size();
        if (n < 2)
            return nullptr;
        return &m_plan.items[m_trainLabelled[qsizetype((t + 1 + key % quint64(n - 1)) % n)]];
    }

    // data.yaml (with the training command), classes.txt, manifest.
    bool writeDescription()
    {
        if (!m_writer.fixedFile(QStringLiteral("data.yaml"),
                                dataYamlOf(m_options, m_plan, m_folder)))
            return failed(m_writer.message);
        QStringList classNames;
        for (const MarkerClass &c : m_plan.markers.classes())
            classNames << c.name;
        if (!m_writer.fixedFile(QStringLiteral("classes.txt"),
                                (classNames.join(u'\n') + u'\n').toUtf8()))
            return failed(m_writer.message);
        m_s.filesWritten = int(m_writer.written.size());
        ExportManifest manifest;
        manifest.complete = !m_s.cancelled;
        manifest.startedNs = m_startedNs;
        manifest.project = m_plan.projectFile;
        manifest.format = keyword(m_options.format);
        manifest.dictionary = m_plan.markers.dictionary();
        manifest.files = m_writer.written;
        manifest.images = m_writer.images;
        QString message;
        if (!m_folder.replaceFile(QString::fromLatin1(DatasetExporter::kManifest),
                                  manifest.toJson(), &message))
            return failed(message);
        return true;
    }

    // Problems of files this export did not write (a --force export beside someone's files) are
    // theirs: said, but no failure of the export.
    bool validate()
    {
        QSet<QString> ours;
        for (const ManifestFile &f : m_writer.written)
            ours.insert(m_folder.filePath(f.path));
        for (const QString &problem :
             DatasetValidator::validate(m_folder.path(), m_options.format)) {
            QString file = problem.section(QStringLiteral(": "), 0, 0);
            file = file.section(QStringLiteral(" line "), 0, 0);
            if (ours.contains(file) || !file.startsWith(m_folder.path() + u'/'))
                m_s.problems << problem;
            else
                m_s.foreign << problem;
        }
        if (!m_s.problems.isEmpty()) {
            if (m_error)
                *m_error = QStringLiteral("the written dataset fails validation: %1")
                               .arg(m_s.problems.first());
            return false;
        }
        return true;
    }

    const ExportOptions &m_options;
    const ExportPlan &m_plan;
    ExportSummary &m_s;
    QString *m_error;
    const DatasetExporter::Progress &m_progress;
    const qint64 m_startedNs = QDateTime::currentMSecsSinceEpoch() * 1000000LL;
    OutputFolder m_folder;
    ExportWriter m_writer;
    const Augmenter m_augmenter;
    QList<QString> m_names;
    QList<qsizetype> m_trainLabelled;
    QHash<qint64, QString> m_exported; // frame -> its image as exported
    int m_total = 0;
    int m_done = 0;
};
} // namespace

bool DatasetExporter::write(const ExportOptions &options, const ExportPlan &plan,
                            ExportSummary *summary, QString *error, const Progress &progress)
{
    ExportSummary local;
    return WriteRun(options, plan, summary ? *summary : local, error, progress).run();
}

} // namespace markerlabel
