#pragma once

#include <QElapsedTimer>
#include <QString>

namespace markerlabel {

// Progress on stderr: a redrawn bar on a terminal, a plain line every 10 % otherwise (logs, CI).
class ProgressPrinter
{
public:
    explicit ProgressPrinter(QString label);
    void update(int done, int total);
    void finish();

private:
    QString m_label;
    bool m_tty;
    int m_lastDecile = -1;
    bool m_drawn = false;
    QElapsedTimer m_sinceDraw;
};

} // namespace markerlabel
