#pragma once

#include "domain/keywords.h"
#include "evaluation/sweep.h"
#include "jobs/job.h"
#include "project/projectstore.h"

#include <QTimer>

#include <array>

namespace markerlabel {

enum class SweepFrames { Test, Reviewed, Export };
// The words of --frames (Export is chosen with --export DIR, not by a word).
constexpr std::array<std::pair<SweepFrames, const char *>, 2> keywordTable(SweepFrames)
{
    return {{{SweepFrames::Test, "test"}, {SweepFrames::Reviewed, "reviewed"}}};
}

struct SweepRequest {
    QString model;          // an Ultralytics ONNX export, or
    QString predictionsDir; // a folder of `yolo predict save_txt=True save_conf=True` files
    SweepFrames frames = SweepFrames::Test;
    QString exportDir; // with SweepFrames::Export: that export's test split, judged by its label
                       // files; its data.yaml names the classes
    SweepOptions options;
    double nmsIou = 0.7; // Ultralytics' default
};

// A sweep on a project: picks the frames and their reviewed labels as ground truth (on the
// store's thread, quick), gets the model's detections (inference once, at the lowest threshold)
// and the OpenCV baselines' on a worker, caching each in the project as it arrives so an
// interrupted run keeps its work, then Sweep::run. The store's thread stays free throughout.
class SweepJob : public Job
{
    Q_OBJECT
public:
    SweepJob(ProjectStore *store, SweepRequest request, QObject *parent = nullptr);
    ~SweepJob() override;

    const SweepResult &result() const { return m_result; }
    const QStringList &problems() const { return m_problems; } // lines or frames left out

protected:
    void run() override;

private:
    struct Plan;
    struct Stage;
    struct Shared;
    bool prepare(QString *error);
    void countTruth(const SweepFrame &frame, const QList<Label> &projectLabels);
    bool addModelStage(QString *error);
    bool addBaselineStages(QString *error);
    void flush();
    void onWorkerDone();

    ProjectStore *m_store;
    SweepRequest m_request;
    std::unique_ptr<Plan> m_plan;
    std::shared_ptr<Shared> m_shared; // written by the worker, read here under its mutex
    QTimer m_flushTimer;
    bool m_storeFailed = false;
    SweepResult m_result;
    QStringList m_problems;
};

} // namespace markerlabel
