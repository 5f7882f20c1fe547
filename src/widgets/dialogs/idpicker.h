#pragma once

#include "domain/markerset.h"

#include <QDialog>

class QLineEdit;
class QListWidget;

namespace markerlabel {

// Picks a marker ID from the project's whitelist: type digits or part of a name ("CS1", "M-")
// and the list narrows; Enter takes the highlighted entry.
class IdPicker : public QDialog
{
    Q_OBJECT
public:
    IdPicker(const MarkerSet &markers, QWidget *parent = nullptr);
    void setInitialText(const QString &text);
    // The label's ID now, highlighted, so Enter keeps it and Down/Up start from it.
    void setCurrentId(int markerId);
    // Beside a rectangle (global coordinates), never over it: right, else left, else below.
    void placeBeside(const QRect &global);

signals:
    void picked(int markerId);

protected:
    bool eventFilter(QObject *watched, QEvent *event) override;

private:
    void filter(const QString &text);
    void takeCurrent();

    MarkerSet m_markers;
    QLineEdit *m_input;
    QListWidget *m_list;
};

} // namespace markerlabel
