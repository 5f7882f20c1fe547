#include "progressprinter.h"

#include <cstdio>
#include <unistd.h>

namespace markerlabel {

ProgressPrinter::ProgressPrinter(QString label)
    : m_label(std::move(label))
    , m_tty(isatty(STDERR_FILENO) == 1)
{}

void ProgressPrinter::update(int done, int total)
{
    if (total <= 0)
        return;
    if (m_tty) {
        if (m_drawn && m_sinceDraw.isValid() && m_sinceDraw.elapsed() < 100 && done < total)
            return;
        constexpr int width = 30;
        const int filled = int(qint64(width) * done / total);
        std::fprintf(stderr, "\r%s [%s%s] %d/%d", qPrintable(m_label),
                     QByteArray(filled, '#').constData(),
                     QByteArray(width - filled, ' ').constData(), done, total);
        std::fflush(stderr);
        m_drawn = true;
        m_sinceDraw.start();
        return;
    }
    const int decile = int(qint64(10) * done / total);
    if (decile != m_lastDecile) {
        m_lastDecile = decile;
        std::fprintf(stderr, "%s: %d/%d\n", qPrintable(m_label), done, total);
    }
}

void ProgressPrinter::finish()
{
    if (m_tty && m_drawn)
        std::fprintf(stderr, "\n");
    m_drawn = false;
}

} // namespace markerlabel
