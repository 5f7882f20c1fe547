#pragma once

#include "project/projectstore.h"
#include "review/framelistmodel.h"

#include <QMainWindow>

#include <memory>

namespace Ui {
class MainWindow;
}

namespace markerlabel {

class FrameCanvas;

// The review window: the project's frames on the left, the current frame with its labels on the
// right. Owns the open ProjectStore.
class MainWindow : public QMainWindow
{
    Q_OBJECT
public:
    explicit MainWindow(QWidget *parent = nullptr);
    ~MainWindow() override;

    bool openProject(const QString &file, QString *error = nullptr);
    FrameListModel *frameModel() { return &m_frames; }
    FrameCanvas *canvas() { return m_canvas; }
    qint64 currentFrameId() const { return m_currentFrameId; }
    const QList<Label> &currentLabels() const { return m_currentLabels; }

private:
    void chooseProject();
    void showFrameAt(const QModelIndex &index);

    std::unique_ptr<Ui::MainWindow> m_ui;
    FrameCanvas *m_canvas = nullptr;
    ProjectStore m_store;
    MarkerSet m_markers;
    FrameListModel m_frames;
    qint64 m_currentFrameId = 0;
    QList<Label> m_currentLabels;
};

} // namespace markerlabel
