#include "app/plots/run_csv.h"

#include <QFile>
#include <QStringList>
#include <cmath>

namespace skygraph::app {

namespace {
const QStringList kHeader = {"episode", "return", "steps", "actions", "sim_time", "wall_time"};
constexpr qint64 kMaxBytes = qint64{1} << 30;
}  // namespace

QString readEpisodesCsv(const QString& dir, std::vector<EpisodeRow>& rows) {
  rows.clear();
  QFile f(dir + "/episodes.csv");
  if (!f.exists()) return QObject::tr("%1 has no episodes.csv: it is not a run directory").arg(dir);
  if (f.size() > kMaxBytes) return QObject::tr("%1 is over 1 GiB").arg(f.fileName());
  if (!f.open(QIODevice::ReadOnly)) return QObject::tr("%1: %2").arg(f.fileName(), f.errorString());
  const QList<QByteArray> lines = f.readAll().split('\n');
  if (lines.isEmpty() || QString::fromUtf8(lines.front()).trimmed().split(',') != kHeader)
    return QObject::tr("%1:1: the header is not %2").arg(f.fileName(), kHeader.join(','));
  for (qsizetype i = 1; i < lines.size(); ++i) {
    const QString line = QString::fromUtf8(lines[i]).trimmed();
    if (line.isEmpty()) continue;
    const QStringList cols = line.split(',');
    if (cols.size() != kHeader.size())
      return QObject::tr("%1:%2: %3 columns, not %4")
          .arg(f.fileName())
          .arg(i + 1)
          .arg(cols.size())
          .arg(kHeader.size());
    double v[6];
    for (int c = 0; c < 6; ++c) {
      bool ok = false;
      v[c] = cols[c].toDouble(&ok);
      if (!ok || !std::isfinite(v[c]))
        return QObject::tr("%1:%2: %3 '%4' is not a number")
            .arg(f.fileName())
            .arg(i + 1)
            .arg(kHeader[c], cols[c].left(40));
    }
    rows.push_back({v[0], v[1], v[2], v[3], v[4], v[5]});
  }
  return {};
}

}  // namespace skygraph::app
