#include "startpage.h"

#include <QFileInfo>
#include <QLabel>
#include <QListWidget>
#include <QPushButton>
#include <QStyle>
#include <QVBoxLayout>

namespace markerlabel {

StartPage::StartPage(QWidget *parent)
    : QWidget(parent)
    , m_recent(new QListWidget(this))
{
    setObjectName(QStringLiteral("startPage"));
    m_recent->setObjectName(QStringLiteral("startRecent"));
    m_recent->setTextElideMode(Qt::ElideMiddle);
    auto *title = new QLabel(
        tr("<h2>MarkerLabel</h2>Label ArUco markers for YOLO: open a project, or start one from "
           "a folder of frames, a video or a ROS bag. You can also drop any of them here."),
        this);
    title->setWordWrap(true);
    auto button = [this](const QString &text, const char *name, QStyle::StandardPixmap icon) {
        auto *b = new QPushButton(style()->standardIcon(icon), text, this);
        b->setObjectName(QString::fromLatin1(name));
        b->setMinimumHeight(36);
        return b;
    };
    QPushButton *open = button(tr("Open project…"), "startOpen", QStyle::SP_DialogOpenButton);
    QPushButton *folder =
        button(tr("Open a folder of frames…"), "startFolder", QStyle::SP_DirOpenIcon);
    QPushButton *video = button(tr("Open a video…"), "startVideo", QStyle::SP_MediaPlay);
    QPushButton *bag = button(tr("Open a ROS bag…"), "startBag", QStyle::SP_DriveHDIcon);
    connect(open, &QPushButton::clicked, this, &StartPage::openProjectClicked);
    connect(folder, &QPushButton::clicked, this, &StartPage::openFolderClicked);
    connect(video, &QPushButton::clicked, this, &StartPage::openVideoClicked);
    connect(bag, &QPushButton::clicked, this, &StartPage::openBagClicked);
    connect(m_recent, &QListWidget::itemActivated, this, [this](QListWidgetItem *item) {
        emit recentChosen(item->data(Qt::UserRole).toString());
    });
    auto *column = new QVBoxLayout;
    column->addWidget(title);
    column->addSpacing(12);
    column->addWidget(open);
    column->addWidget(folder);
    column->addWidget(video);
    column->addWidget(bag);
    column->addSpacing(12);
    column->addWidget(new QLabel(tr("<b>Recent projects</b> (double-click or Enter opens)"), this));
    column->addWidget(m_recent, 1);
    auto *centre = new QHBoxLayout(this);
    centre->addStretch(1);
    centre->addLayout(column, 3);
    centre->addStretch(1);
}

void StartPage::setRecent(const QStringList &projects)
{
    m_recent->clear();
    for (const QString &file : projects) {
        auto *item = new QListWidgetItem(
            QStringLiteral("%1 — %2").arg(QFileInfo(file).fileName(), file), m_recent);
        item->setData(Qt::UserRole, file);
        item->setToolTip(file);
    }
    if (projects.isEmpty())
        new QListWidgetItem(tr("(none yet)"), m_recent);
}

} // namespace markerlabel
