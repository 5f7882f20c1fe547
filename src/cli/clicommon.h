#pragma once

// What every markerlabel-cli command shares: exit codes, printing, option parsing with --help,
// the files a command must never write over, opening a project only to read it.

#include "files/outputguard.h"
#include "jobs/job.h"
#include "project/projectstore.h"

#include <QCommandLineParser>
#include <QStringList>

#include <atomic>

namespace markerlabel::cli {

inline constexpr int kOk = 0;
inline constexpr int kInputsFailed = 1;
inline constexpr int kUsage = 2;

extern std::atomic<bool> interrupted; // set by SIGINT/SIGTERM: long commands stop cleanly
extern QString *helpCapture;          // while the manual page is made, --help texts land here

void printErr(const QString &text);
void printOut(const QString &text);
int usageError(const QString &command, const QString &message);
// Parses `args` (starting with the subcommand). Returns -1 to go on, or an exit code.
int parse(QCommandLineParser &parser, const QString &command, const QString &description,
          const QStringList &args);
// What a command must never write over: the project, its inputs, its frames.
ProtectedFiles protectedFilesOf(const ProjectStore &store, const QStringList &inputs = {});
// A project this command created and then put nothing into is removed again.
void discardIfEmptyAndNew(ProjectStore &store, bool existedBefore);
// Without the write lock (the window may have the project open); migrates an older schema once.
bool openForReading(ProjectStore &store, const QString &file, QString *error);
void printSummary(const ProjectStore &store);
// Starts `job` and waits for it, printing its progress under `label` (the step's title is
// added when it changes); Ctrl-C cancels it. Returns when finished() was emitted.
void runJob(Job &job, const QString &label);

// The commands, one file each under commands/.
int runDemo(const QStringList &args);
int runAnnotate(const QStringList &args);
int runMerge(const QStringList &args);
int runReport(const QStringList &args);
int runSummary(const QStringList &args);
int runExport(const QStringList &args);
int runImportYolo(const QStringList &args);
int runSweep(const QStringList &args);
int runAssist(const QStringList &args);
int runBagInfo(const QStringList &args);

} // namespace markerlabel::cli
