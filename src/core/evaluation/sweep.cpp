#include "evaluation/sweep.h"

#include <algorithm>

#include <QDir>
#include <QJsonArray>
#include <QJsonDocument>
#include <QSaveFile>

#include <cmath>

namespace markerlabel {

namespace {
QString rate(double v)
{
    return QString::number(v, 'f', 6);
}

QJsonObject countsJson(const MatchCounts &c)
{
    return QJsonObject{{"recognition_rate", c.recognitionRate()},
                       {"misidentification_rate", c.misidentificationRate()},
                       {"correct", c.correct},
                       {"wrong_id", c.wrongId},
                       {"false_detections", c.falseDetections},
                       {"missed", c.missed},
                       {"ground_truth", c.groundTruth},
                       {"detections", c.detections}};
}
} // namespace

std::optional<QList<double>> Sweep::parseThresholds(const QString &text, QString *error)
{
    auto fail = [&](const QString &message) -> std::optional<QList<double>> {
        if (error)
            *error = message;
        return std::nullopt;
    };
    const QStringList parts = text.split(u':');
    if (parts.size() != 3)
        return fail(
            QStringLiteral("thresholds '%1' are not FROM:TO:STEP (e.g. 0.3:0.8:0.1)").arg(text));
    bool a = false, b = false, c = false;
    const double from = parts[0].toDouble(&a), to = parts[1].toDouble(&b),
                 step = parts[2].toDouble(&c);
    if (!a || !b || !c || !std::isfinite(from) || !std::isfinite(to) || !std::isfinite(step) ||
        from < 0 || to > 1 || from > to || step <= 0)
        return fail(
            QStringLiteral("thresholds '%1' need 0 <= FROM <= TO <= 1 and STEP > 0").arg(text));
    QList<double> values;
    for (int i = 0;; ++i) {
        const double t = from + i * step;
        if (t > to + 1e-9 || i > 1000)
            break;
        values << std::round(t * 1e6) / 1e6;
    }
    return values;
}

namespace {
using Detections = QHash<qint64, QList<Detection>>;

MatchCounts countsOver(const QList<SweepFrame> &frames, const Detections &detections,
                       double threshold)
{
    MatchCounts counts;
    for (const SweepFrame &f : frames)
        counts += matchFrame(f.truth, detections.value(f.frameId), threshold);
    return counts;
}

// The highest recognition under the ceiling, else the best difference; with the reason.
void recommend(SweepResult &result, const SweepOptions &options)
{
    double best = -1e9;
    bool anyModelRow = false;
    for (const SweepRow &row : result.rows) {
        if (row.method != QLatin1String("model"))
            continue;
        anyModelRow = true;
        const double r = row.counts.recognitionRate(), m = row.counts.misidentificationRate();
        const double score =
            options.maxMisidentification ? (m <= *options.maxMisidentification ? r : -1e9) : r - m;
        if (score > best + 1e-12) {
            best = score;
            result.recommended = row.threshold;
        }
    }
    if (!anyModelRow) {
        result.recommended.reset();
        result.recommendation = QStringLiteral("the model gave no results for any frame");
    } else if (options.maxMisidentification && best <= -1e9) {
        result.recommended.reset();
        result.recommendation =
            QStringLiteral("no threshold keeps misidentification at or below %1")
                .arg(*options.maxMisidentification);
    } else if (result.recommended) {
        result.recommendation =
            options.maxMisidentification
                ? QStringLiteral("highest recognition with misidentification <= %1")
                      .arg(*options.maxMisidentification)
                : QStringLiteral("highest recognition rate minus misidentification rate");
    }
}

// Per sharpness bucket at threshold `at`, and which frames one method got right where the
// other did not.
void compareByCondition(SweepResult &result, const QList<SweepFrame> &frames,
                        const Detections *model, const Detections *openCv, double at,
                        const SweepOptions &options)
{
    auto bucketOf = [&](const SweepFrame &f) {
        return f.sharpness < options.lowSharpness    ? QStringLiteral("low sharpness")
               : f.sharpness < options.highSharpness ? QStringLiteral("medium sharpness")
                                                     : QStringLiteral("high sharpness");
    };
    for (const QString &bucket :
         {QStringLiteral("low sharpness"), QStringLiteral("medium sharpness"),
          QStringLiteral("high sharpness")}) {
        QList<SweepFrame> inBucket;
        for (const SweepFrame &f : frames)
            if (bucketOf(f) == bucket)
                inBucket << f;
        if (inBucket.isEmpty())
            continue;
        if (model)
            result.conditions.append(
                {bucket, QStringLiteral("model"), at, countsOver(inBucket, *model, at)});
        if (openCv)
            result.conditions.append({bucket, QStringLiteral("opencv_default"), std::nullopt,
                                      countsOver(inBucket, *openCv, 0.0)});
    }
    if (!model || !openCv)
        return;
    for (const SweepFrame &f : frames) {
        const MatchCounts m = matchFrame(f.truth, model->value(f.frameId), at);
        const MatchCounts o = matchFrame(f.truth, openCv->value(f.frameId), 0.0);
        if (m.correct > o.correct)
            result.modelRightOpencvMissed << f.displayName;
        else if (o.correct > m.correct)
            result.opencvRightModelMissed << f.displayName;
    }
}
} // namespace

SweepResult Sweep::run(const QList<SweepFrame> &frames, const Detections &model,
                       const QHash<QString, Detections> &baselines, const SweepOptions &options)
{
    SweepResult result;
    result.frames = int(frames.size());
    const bool haveModel = !model.isEmpty() || options.modelEvaluated;
    if (haveModel)
        for (double t : options.thresholds)
            result.rows << SweepRow{QStringLiteral("model"), t, countsOver(frames, model, t)};
    for (const QString &method :
         {QStringLiteral("opencv_default"), QStringLiteral("opencv_robust")})
        if (baselines.contains(method))
            result.rows << SweepRow{method, std::nullopt,
                                    countsOver(frames, baselines.value(method), 0.0)};
    recommend(result, options);
    const double at = result.recommended.value_or(
        options.thresholds.isEmpty() ? 0.5 : options.thresholds.first());
    const auto openCv = baselines.constFind(QStringLiteral("opencv_default"));
    compareByCondition(result, frames, haveModel ? &model : nullptr,
                       openCv != baselines.cend() ? &*openCv : nullptr, at, options);
    return result;
}

QString Sweep::csvHeader()
{
    return QStringLiteral("method,threshold,recognition_rate,misidentification_rate,correct,wrong_"
                          "id,false_detections,"
                          "missed,ground_truth,detections");
}

QString Sweep::toCsv(const SweepResult &result)
{
    QStringList lines{csvHeader()};
    for (const SweepRow &r : result.rows)
        lines << QStringLiteral("%1,%2,%3,%4,%5,%6,%7,%8,%9,%10")
                     .arg(r.method, r.threshold ? QString::number(*r.threshold, 'f', 2) : QString(),
                          rate(r.counts.recognitionRate()), rate(r.counts.misidentificationRate()))
                     .arg(r.counts.correct)
                     .arg(r.counts.wrongId)
                     .arg(r.counts.falseDetections)
                     .arg(r.counts.missed)
                     .arg(r.counts.groundTruth)
                     .arg(r.counts.detections);
    return lines.join(u'\n') + u'\n';
}

QJsonObject SweepResult::toJson() const
{
    QJsonArray rowsJson, conditionsJson;
    for (const SweepRow &r : rows) {
        QJsonObject o = countsJson(r.counts);
        o.insert(QStringLiteral("method"), r.method);
        o.insert(QStringLiteral("threshold"),
                 r.threshold ? QJsonValue(*r.threshold) : QJsonValue());
        rowsJson.append(o);
    }
    for (const Condition &c : conditions) {
        QJsonObject o = countsJson(c.counts);
        o.insert(QStringLiteral("condition"), c.bucket);
        o.insert(QStringLiteral("method"), c.method);
        o.insert(QStringLiteral("threshold"),
                 c.threshold ? QJsonValue(*c.threshold) : QJsonValue());
        conditionsJson.append(o);
    }
    return QJsonObject{
        {"frames", frames},
        {"truth_labels", truthLabels},
        {"truth_from_robust_passes", truthFromRobustPasses},
        {"rows", rowsJson},
        {"recommended_threshold", recommended ? QJsonValue(*recommended) : QJsonValue()},
        {"recommendation", recommendation},
        {"conditions", conditionsJson},
        {"model_right_opencv_missed", QJsonArray::fromStringList(modelRightOpencvMissed)},
        {"opencv_right_model_missed", QJsonArray::fromStringList(opencvRightModelMissed)}};
}

QString SweepResult::truthWarning() const
{
    if (truthFromRobustPasses == 0)
        return {};
    return QStringLiteral("%1 of %2 ground-truth labels are reads of the robust passes that a "
                          "person accepted (OpenCV's "
                          "defaults missed them): the robust baseline is measured partly against "
                          "its own output, so its "
                          "recognition rate is an upper bound")
        .arg(truthFromRobustPasses)
        .arg(truthLabels);
}

bool Sweep::write(const SweepResult &result, const QString &dir, QString *error)
{
    if (!QDir().mkpath(dir)) {
        if (error)
            *error = QStringLiteral("cannot create %1").arg(dir);
        return false;
    }
    const QList<QPair<QString, QByteArray>> files{
        {QStringLiteral("sweep.csv"), toCsv(result).toUtf8()},
        {QStringLiteral("sweep.json"), QJsonDocument(result.toJson()).toJson()}};
    for (const auto &[name, bytes] : files) {
        QSaveFile file(QDir(dir).filePath(name));
        if (!file.open(QIODevice::WriteOnly) || file.write(bytes) != bytes.size() ||
            !file.commit()) {
            if (error)
                *error =
                    QStringLiteral("cannot write %1: %2").arg(file.fileName(), file.errorString());
            return false;
        }
    }
    return true;
}

} // namespace markerlabel
