#include "app/inspector/inspector.h"

#include <QCheckBox>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QFormLayout>
#include <QLabel>
#include <QLineEdit>
#include <QScrollArea>
#include <QSpinBox>
#include <QUndoStack>
#include <QVBoxLayout>
#include <cmath>
#include <limits>

#include "app/document/commands.h"

namespace skygraph::app {

namespace {

QString qstr(const std::string& s) { return QString::fromStdString(s); }

// What a typed value reads as in a line edit: JSON, with bare strings unquoted.
QString asText(const Json& v) {
  if (v.is_string()) return qstr(v.get<std::string>());
  return qstr(v.dump());
}

Json fromText(const QString& text) {
  Json v = Json::parse(text.toStdString(), nullptr, false);
  if (v.is_discarded()) return Json(text.toStdString());
  return v;
}

}  // namespace

Inspector::Inspector(GraphDocument* doc, QUndoStack* undo, QWidget* parent)
    : QWidget(parent), doc_(doc), undo_(undo) {
  auto* outer = new QVBoxLayout(this);
  title_ = new QLabel(this);
  title_->setTextFormat(Qt::RichText);
  help_ = new QLabel(this);
  help_->setWordWrap(true);
  help_->setTextInteractionFlags(Qt::TextSelectableByMouse);
  error_ = new QLabel(this);
  error_->setWordWrap(true);
  error_->setStyleSheet("color: #c62828;");
  auto* body = new QWidget(this);
  form_ = new QFormLayout(body);
  form_->setFieldGrowthPolicy(QFormLayout::AllNonFixedFieldsGrow);
  auto* scroll = new QScrollArea(this);
  scroll->setWidget(body);
  scroll->setWidgetResizable(true);
  scroll->setFrameShape(QFrame::NoFrame);
  outer->addWidget(title_);
  outer->addWidget(help_);
  outer->addWidget(scroll, 1);
  outer->addWidget(error_);
  connect(doc_, &GraphDocument::paramChanged, this, [this](const QString& id, const QString&) {
    if (id == node_) rebuild();
  });
  connect(doc_, &GraphDocument::graphParamChanged, this, [this] {
    if (node_.isEmpty()) rebuild();
  });
  connect(doc_, &GraphDocument::nodeRemoved, this, [this](const QString& id) {
    if (id == node_) showNode({});
  });
  connect(doc_, &GraphDocument::nodeRenamed, this, [this](const QString& a, const QString& b) {
    if (a == node_) showNode(b);
  });
  connect(doc_, &GraphDocument::reset, this, [this] { showNode({}); });
  rebuild();
}

void Inspector::showNode(const QString& id) {
  node_ = id;
  rebuild();
}

QString Inspector::check(const ParamSpec& spec, const Json& value) const {
  if (value.is_string() && value.get<std::string>().rfind('$', 0) == 0) {
    const std::string name = value.get<std::string>().substr(1);
    if (name.rfind('$', 0) == 0) return {};
    if (!doc_->graphParams().contains(name))
      return tr("there is no graph parameter '%1'").arg(qstr(name));
    return {};
  }
  const DocNode* n = doc_->node(node_);
  if (!n) return {};
  auto probe = doc_->registry().create(n->type.toStdString());
  if (!probe) return {};
  ParamBase* p = probe->param(spec.name);
  if (!p) return {};
  if (auto err = p->set(value)) return qstr(*err);
  return {};
}

void Inspector::commit(const QString& name, const Json& value) {
  if (rebuilding_) return;
  if (node_.isEmpty()) {
    undo_->push(new SetGraphParamCommand(doc_, name, value));
    return;
  }
  const DocNode* n = doc_->node(node_);
  if (!n) return;
  const auto* type = doc_->nodeType(n->type);
  const ParamSpec* spec = type ? type->param(name.toStdString()) : nullptr;
  if (spec) {
    const QString err = check(*spec, value);
    if (!err.isEmpty()) {
      error_->setText(tr("%1: %2").arg(name, err));
      return;
    }
  }
  error_->clear();
  const std::string key = name.toStdString();
  if (n->params.contains(key) && n->params[key] == value) return;
  undo_->push(new SetParamCommand(doc_, node_, name, value));
}

QWidget* Inspector::editorFor(const ParamSpec& spec, const Json& current, bool is_set) {
  const QString name = qstr(spec.name);
  const std::string& t = spec.type->name;
  const bool reference = current.is_string() && current.get<std::string>().rfind('$', 0) == 0;
  QWidget* w = nullptr;
  if (!reference && t == "bool") {
    auto* c = new QCheckBox;
    c->setChecked(current.is_boolean() && current.get<bool>());
    connect(c, &QCheckBox::toggled, this, [this, name](bool on) { commit(name, Json(on)); });
    w = c;
  } else if (!reference && t == "string" && !spec.limits.choices.empty()) {
    auto* c = new QComboBox;
    for (const auto& choice : spec.limits.choices) c->addItem(qstr(choice));
    c->setCurrentText(current.is_string() ? qstr(current.get<std::string>()) : QString());
    connect(c, &QComboBox::currentTextChanged, this,
            [this, name](const QString& s) { commit(name, Json(s.toStdString())); });
    w = c;
  } else if (!reference && t == "int" && current.is_number()) {
    auto* s = new QSpinBox;
    s->setRange(spec.limits.min ? static_cast<int>(std::max(-2e9, *spec.limits.min))
                                : std::numeric_limits<int>::min(),
                spec.limits.max ? static_cast<int>(std::min(2e9, *spec.limits.max))
                                : std::numeric_limits<int>::max());
    s->setValue(current.get<int>());
    s->setKeyboardTracking(false);
    connect(s, &QSpinBox::valueChanged, this, [this, name](int v) { commit(name, Json(v)); });
    w = s;
  } else if (!reference && t == "real" && current.is_number()) {
    auto* s = new QDoubleSpinBox;
    s->setDecimals(6);
    s->setRange(spec.limits.min.value_or(-1e12), spec.limits.max.value_or(1e12));
    const double v = current.get<double>();
    s->setSingleStep(v != 0 ? std::pow(10.0, std::floor(std::log10(std::fabs(v)))) / 10 : 0.1);
    s->setValue(v);
    s->setKeyboardTracking(false);
    if (!spec.limits.unit.empty()) s->setSuffix(" " + qstr(spec.limits.unit));
    connect(s, &QDoubleSpinBox::valueChanged, this, [this, name](double x) { commit(name, Json(x)); });
    w = s;
  } else {
    // Vectors, matrices, lists, strings and "$param" references: typed as text, checked on Enter.
    auto* e = new QLineEdit(asText(current));
    connect(e, &QLineEdit::editingFinished, this,
            [this, name, e] { commit(name, fromText(e->text())); });
    w = e;
  }
  QString tip = qstr(spec.help) + "\n" + tr("type: %1").arg(qstr(t));
  const std::string range = formatRange(spec.limits.min, spec.limits.max);
  if (!range.empty()) tip += ", " + qstr(range);
  if (!spec.limits.unit.empty()) tip += ", " + tr("unit: %1").arg(qstr(spec.limits.unit));
  if (!spec.limits.choices.empty()) tip += ", " + tr("one of the listed choices");
  tip += "\n" + (is_set ? tr("set in the file") : tr("default"));
  w->setToolTip(tip);
  return w;
}

void Inspector::rebuild() {
  rebuilding_ = true;
  while (form_->rowCount() > 0) form_->removeRow(0);
  error_->clear();
  if (node_.isEmpty()) {
    title_->setText(tr("<b>Graph</b> %1").arg(doc_->name().toHtmlEscaped()));
    help_->setText(doc_->description());
    for (const auto& [name, decl] : doc_->graphParams().items()) {
      const Json value = decl.is_object() ? decl.value("value", Json()) : decl;
      auto* e = new QLineEdit(asText(value));
      const QString n = qstr(name);
      connect(e, &QLineEdit::editingFinished, this, [this, n, e] { commit(n, fromText(e->text())); });
      if (decl.is_object() && decl.contains("help")) e->setToolTip(qstr(decl.value("help", "")));
      form_->addRow(n, e);
    }
    if (doc_->graphParams().empty()) form_->addRow(new QLabel(tr("This graph has no parameters.")));
    rebuilding_ = false;
    return;
  }
  const DocNode* n = doc_->node(node_);
  const NodeType* type = n ? doc_->nodeType(n->type) : nullptr;
  if (!n || !type) {
    title_->setText(tr("<b>%1</b>").arg(node_.toHtmlEscaped()));
    help_->setText(n ? tr("Unknown node type '%1'.").arg(n->type) : QString());
    rebuilding_ = false;
    return;
  }
  title_->setText(tr("<b>%1</b> &nbsp;<i>%2</i> &nbsp;[%3]")
                      .arg(n->id.toHtmlEscaped(), n->type.toHtmlEscaped(),
                           qstr(type->info.category).toHtmlEscaped()));
  help_->setText(qstr(type->info.help));
  for (const ParamSpec& spec : type->params) {
    const bool is_set = n->params.contains(spec.name);
    const Json current = is_set ? n->params[spec.name] : spec.default_value;
    QString label = qstr(spec.name);
    if (spec.limits.required) label += " *";
    form_->addRow(label, editorFor(spec, current, is_set));
  }
  if (type->params.empty()) form_->addRow(new QLabel(tr("This node has no parameters.")));
  rebuilding_ = false;
}

}  // namespace skygraph::app
