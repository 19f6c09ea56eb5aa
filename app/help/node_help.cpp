#include "app/help/node_help.h"

#include <QStringList>

namespace skygraph::app {
namespace {

QString esc(const std::string& s) {
  return QString::fromStdString(s).toHtmlEscaped();
}

QString kindName(PortKind k) {
  return QString::fromLatin1(portKindName(k));
}

}  // namespace

QString nodeHelpHtml(const NodeType& type) {
  QString html =
      "<h3>" + esc(type.info.name) + " <small>[" + esc(type.info.category) + "]</small></h3>";
  // Paragraphs as written; the help texts keep equations as "(eq. 4.18)" and plain formulas.
  for (const QString& para : QString::fromStdString(type.info.help).split("\n\n"))
    html += "<p>" + para.toHtmlEscaped().replace('\n', "<br>") + "</p>";
  if (!type.ports.empty()) {
    html +=
        "<h4>Ports</h4><table cellspacing=0 cellpadding=3 border=1>"
        "<tr><th>port</th><th>kind</th><th>type</th><th>what it is</th></tr>";
    for (const PortSpec& p : type.ports)
      html += "<tr><td><b>" + esc(p.name) + "</b></td><td>" + kindName(p.kind) +
              (p.required ? QStringLiteral(", required") : QString()) + "</td><td>" +
              (p.type ? esc(p.type->name) : QString()) + "</td><td>" + esc(p.help) + "</td></tr>";
    html += "</table>";
  }
  html += "<h4>Parameters</h4>";
  if (type.params.empty()) return html + "<p>None.</p>";
  html +=
      "<table cellspacing=0 cellpadding=3 border=1>"
      "<tr><th>parameter</th><th>type</th><th>default</th><th>range, unit</th><th>what it "
      "is</th></tr>";
  for (const ParamSpec& p : type.params) {
    QStringList range;
    if (const std::string r = formatRange(p.limits.min, p.limits.max); !r.empty()) range << esc(r);
    if (!p.limits.unit.empty()) range << esc(p.limits.unit);
    if (!p.limits.choices.empty()) {
      QStringList c;
      for (const auto& s : p.limits.choices) c << esc(s);
      range << "one of " + c.join(", ");
    }
    const QString def =
        p.limits.required ? QStringLiteral("<i>required</i>") : esc(p.default_value.dump());
    html += "<tr><td><b>" + esc(p.name) + "</b></td><td>" +
            (p.type ? esc(p.type->name) : QString()) + "</td><td>" + def + "</td><td>" +
            range.join("; ") + "</td><td>" + esc(p.help) + "</td></tr>";
  }
  return html + "</table>";
}

}  // namespace skygraph::app
