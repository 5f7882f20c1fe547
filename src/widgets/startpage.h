#pragma once

#include <QWidget>

class QListWidget;

namespace markerlabel {

// What the window shows while no project is open: the ways in (open a project, a folder of
// frames, a video, a ROS bag; drop one here) and the recent projects with their full paths.
class StartPage : public QWidget
{
    Q_OBJECT
public:
    explicit StartPage(QWidget *parent = nullptr);
    void setRecent(const QStringList &projects);

signals:
    void openProjectClicked();
    void openFolderClicked();
    void openVideoClicked();
    void openBagClicked();
    void recentChosen(const QString &project);

private:
    QListWidget *m_recent;
};

} // namespace markerlabel
