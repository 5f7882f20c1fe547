#pragma once

#include <QWidget>

namespace markerlabel {

// A translucent sheet over the window listing every review key (from Shortcuts); any key or
// click closes it.
class HelpOverlay : public QWidget
{
    Q_OBJECT
public:
    explicit HelpOverlay(QWidget *parent);
    void toggle();
    QString text() const;

protected:
    void paintEvent(QPaintEvent *event) override;
    void keyPressEvent(QKeyEvent *event) override;
    void mousePressEvent(QMouseEvent *event) override;
    bool eventFilter(QObject *watched, QEvent *event) override;
};

} // namespace markerlabel
