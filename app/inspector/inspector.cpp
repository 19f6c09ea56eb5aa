#include "app/inspector/inspector.h"

#include <QCheckBox>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QEvent>
#include <QFormLayout>
#include <QHBoxLayout>
#include <QInputDialog>
#include <QLabel>
#include <QLineEdit>
#include <QMenu>
#include <QPlainTextEdit>
#include <QRegularExpression>
#include <QScrollArea>
#include <QSpinBox>
#include <QTimer>
#include <QToolButton>
#include <QUndoStack>
#include <QVBoxLayout>
#include <cmath>
#include <limits>

#include "app/document/commands.h"
#include "app/document/graph_params.h"

namespace skygraph::app {

namespace {

QString qstr(const std::string& s) {
  return QString::fromStdString(s);
}

// What a typed value reads as in a line edit: JSON, with bare strings unquoted.
QString asText(const Json& v) {
  if (v.is_string()) return qstr(v.get<std::string>());
  if (v.is_null()) return {};
  return qstr(v.dump());
}

Json fromText(const QString& text) {
  Json v = Json::parse(text.toStdString(), nullptr, false);
  if (v.is_discarded()) return Json(text.trimmed().toStdString());
  return v;
}

bool isReference(const Json& v) {
  return v.is_string() && v.get<std::string>().rfind('$', 0) == 0 &&
         v.get<std::string>().rfind("$$", 0) != 0;
}

// The first sentence (or so) of a help text: enough to read beside the title.
QString summary(const QString& help, int max_chars) {
  if (help.size() <= max_chars) return help;
  const int stop = help.indexOf(QRegularExpression("[.!?](\\s|$)"));
  if (stop > 0 && stop < max_chars) return help.left(stop + 1);
  return help.left(max_chars).section(' ', 0, -2) + QStringLiteral(" …");
}

constexpr int kHelpSummaryChars = 160;

}  // namespace

Inspector::Inspector(GraphDocument* doc, QUndoStack* undo, QWidget* parent)
    : QWidget(parent), doc_(doc), undo_(undo) {
  auto* outer = new QVBoxLayout(this);
  title_ = new QLabel(this);
  title_->setTextFormat(Qt::RichText);
  title_->setWordWrap(true);
  help_ = new QLabel(this);
  help_->setWordWrap(true);
  help_->setTextInteractionFlags(Qt::TextSelectableByMouse);
  more_ = new QToolButton(this);
  more_->setText(tr("More"));
  more_->setCheckable(true);
  more_->setAutoRaise(true);
  more_->setToolTip(tr("Show the node's whole help (F1 opens it in the help panel)"));
  connect(more_, &QToolButton::toggled, this, [this] { rebuild(); });
  auto* help_row = new QHBoxLayout;
  help_row->addWidget(help_, 1);
  help_row->addWidget(more_, 0, Qt::AlignTop);
  error_ = new QLabel(this);
  error_->setObjectName("inspectorError");
  error_->setWordWrap(true);
  error_->setStyleSheet("color: #e53935;");
  body_ = new QWidget(this);
  form_ = new QFormLayout(body_);
  form_->setFieldGrowthPolicy(QFormLayout::AllNonFixedFieldsGrow);
  form_->setRowWrapPolicy(QFormLayout::WrapLongRows);
  auto* scroll = new QScrollArea(this);
  scroll->setWidget(body_);
  scroll->setWidgetResizable(true);
  scroll->setFrameShape(QFrame::NoFrame);
  outer->addWidget(title_);
  outer->addLayout(help_row);
  outer->addWidget(scroll, 1);
  outer->addWidget(error_);
  connect(doc_, &GraphDocument::paramChanged, this, &Inspector::onParamChanged);
  connect(doc_, &GraphDocument::graphParamChanged, this, &Inspector::onGraphParamChanged);
  connect(doc_, &GraphDocument::infoChanged, this, [this] {
    if (!node_.isEmpty()) return;
    // In place, as for parameters: the field the user typed in keeps its focus.
    title_->setText(tr("<b>Graph</b> %1").arg(doc_->name().toHtmlEscaped()));
    if (auto* name = qobject_cast<QLineEdit*>(editor("@name"));
        name && name->text() != doc_->name()) {
      const QSignalBlocker block(name);
      name->setText(doc_->name());
    }
    if (auto* desc = qobject_cast<QPlainTextEdit*>(editor("@description"));
        desc && desc->toPlainText() != doc_->description()) {
      const QSignalBlocker block(desc);
      desc->setPlainText(doc_->description());
    }
  });
  connect(doc_, &GraphDocument::nodeRemoved, this, [this](const QString& id) {
    if (id == node_) showNode({});
  });
  connect(doc_, &GraphDocument::nodeRenamed, this, [this](const QString& a, const QString& b) {
    if (a == node_) {
      node_ = b;
      rebuild();
    }
  });
  connect(doc_, &GraphDocument::reset, this, [this] {
    node_.clear();
    rebuild();
  });
  rebuild();
}

void Inspector::showNode(const QString& id) {
  if (id == node_ && !rows_.isEmpty()) return;  // selection noise: keep the editors and focus
  node_ = id;
  more_->setChecked(false);
  rebuild();
}

QWidget* Inspector::editor(const QString& name) const {
  const auto it = rows_.find(name);
  return it == rows_.end() ? nullptr : it->editor.data();
}

QString Inspector::errorText() const {
  return error_->text();
}

void Inspector::setError(const QString& text) {
  error_->setText(text);
}

bool Inspector::eventFilter(QObject* watched, QEvent* event) {
  // A wheel over a number field the user did not click scrolls the inspector, as in every
  // settings panel; it must not change the value under the pointer by accident.
  if (event->type() == QEvent::FocusOut && watched->objectName() == "graph_description") {
    if (auto* d = qobject_cast<QPlainTextEdit*>(watched))
      setGraphText("description", d->toPlainText());
  }
  if (event->type() == QEvent::Wheel) {
    auto* w = qobject_cast<QWidget*>(watched);
    if (w && !w->hasFocus()) {
      event->ignore();
      return true;
    }
  }
  return QWidget::eventFilter(watched, event);
}

QString Inspector::check(const QString& node, const ParamSpec& spec, const Json& value) const {
  if (isReference(value)) {
    const std::string name = value.get<std::string>().substr(1);
    if (!doc_->graphParams().contains(name))
      return tr("there is no graph parameter '%1'").arg(qstr(name));
    return {};
  }
  const DocNode* n = doc_->node(node);
  if (!n) return {};
  auto probe = doc_->registry().create(n->type.toStdString());
  if (!probe) return {};  // a composite: its parameters are checked where they are used
  ParamBase* p = probe->param(spec.name);
  if (!p) return {};
  if (auto err = p->set(value)) return qstr(*err);
  return {};
}

void Inspector::commit(const QString& node, const QString& name, const Json& value) {
  const DocNode* n = doc_->node(node);
  if (!n) return;  // the node went while its editor still had focus
  const auto* type = doc_->nodeType(n->type);
  const ParamSpec* spec = type ? type->param(name.toStdString()) : nullptr;
  if (spec) {
    const QString err = check(node, *spec, value);
    if (!err.isEmpty()) {
      setError(tr("%1.%2: %3").arg(node, name, err));
      return;
    }
  }
  setError({});
  const std::string key = name.toStdString();
  if (n->params.contains(key) && n->params[key] == value) return;
  if (!n->params.contains(key) && spec && spec->default_value == value) return;
  undo_->push(new SetParamCommand(doc_, node, name, value));
}

void Inspector::commitGraphParam(const QString& name, const Json& value) {
  const Json& decl = doc_->graphParams().value(name.toStdString(), Json());
  const Json current = decl.is_object() ? decl.value("value", Json()) : decl;
  if (current == value) return;
  setError({});
  undo_->push(new SetGraphParamCommand(doc_, name, value));
}

QString Inspector::noteText(const ParamSpec& spec, bool is_set) const {
  QStringList parts;
  if (!spec.help.empty()) parts << qstr(spec.help);
  QStringList facts;
  if (spec.limits.required)
    facts << tr("required");
  else
    facts << tr("default %1")
                 .arg(asText(spec.default_value).isEmpty() ? QStringLiteral("\"\"")
                                                           : asText(spec.default_value));
  const std::string range = formatRange(spec.limits.min, spec.limits.max);
  if (!range.empty()) facts << qstr(range);
  if (!spec.limits.unit.empty()) facts << tr("unit %1").arg(qstr(spec.limits.unit));
  facts << qstr(spec.type->name);
  if (is_set) facts << tr("set in the file");
  parts << facts.join(QStringLiteral(" · "));
  return parts.join('\n');
}

QWidget* Inspector::editorFor(const ParamSpec& spec, const Json& current, const QString& node,
                              Kind& kind) {
  const QString name = qstr(spec.name);
  const std::string& t = spec.type->name;
  const bool reference = isReference(current);
  QWidget* w = nullptr;
  if (!reference && t == "bool") {
    auto* c = new QCheckBox;
    c->setChecked(current.is_boolean() && current.get<bool>());
    connect(c, &QCheckBox::toggled, this,
            [this, node, name](bool on) { commit(node, name, Json(on)); });
    kind = Kind::Check;
    w = c;
  } else if (!reference && t == "string" && !spec.limits.choices.empty()) {
    auto* c = new QComboBox;
    for (const auto& choice : spec.limits.choices) c->addItem(qstr(choice));
    c->setCurrentText(current.is_string() ? qstr(current.get<std::string>()) : QString());
    connect(c, &QComboBox::currentTextChanged, this,
            [this, node, name](const QString& s) { commit(node, name, Json(s.toStdString())); });
    kind = Kind::Choice;
    w = c;
  } else if (!reference && t == "int" && current.is_number()) {
    auto* s = new QSpinBox;
    s->setRange(spec.limits.min ? static_cast<int>(std::max(-2e9, *spec.limits.min))
                                : std::numeric_limits<int>::min(),
                spec.limits.max ? static_cast<int>(std::min(2e9, *spec.limits.max))
                                : std::numeric_limits<int>::max());
    s->setValue(static_cast<int>(current.get<double>()));
    s->setKeyboardTracking(false);
    connect(s, &QSpinBox::valueChanged, this,
            [this, node, name](int v) { commit(node, name, Json(v)); });
    kind = Kind::Int;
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
    connect(s, &QDoubleSpinBox::valueChanged, this,
            [this, node, name](double x) { commit(node, name, Json(x)); });
    kind = Kind::Real;
    w = s;
  } else {
    // Vectors, matrices, lists, strings and "$param" references: typed as text, checked on Enter.
    auto* e = new QLineEdit(asText(current));
    e->setPlaceholderText(spec.limits.required ? tr("required") : QString());
    connect(e, &QLineEdit::editingFinished, this,
            [this, node, name, e] { commit(node, name, fromText(e->text())); });
    kind = Kind::Text;
    w = e;
  }
  w->setObjectName("param_" + name);
  w->setFocusPolicy(Qt::StrongFocus);
  w->installEventFilter(this);
  return w;
}

QToolButton* Inspector::paramMenu(const QString& node, const ParamSpec& spec) {
  // Per parameter: back to the default, or take the value from a graph parameter.
  auto* b = new QToolButton;
  b->setText(QStringLiteral("⋯"));
  b->setAutoRaise(true);
  b->setPopupMode(QToolButton::InstantPopup);
  b->setToolTip(tr("Reset to the default, or use a graph parameter"));
  auto* menu = new QMenu(b);
  const QString name = qstr(spec.name);
  menu->addAction(tr("Reset to default"), this, [this, node, name] {
    const DocNode* n = doc_->node(node);
    if (n && n->params.contains(name.toStdString()))
      undo_->push(new SetParamCommand(doc_, node, name, Json()));
  });
  QMenu* use = menu->addMenu(tr("Use graph parameter"));
  for (const auto& [param, decl] : doc_->graphParams().items()) {
    const QString p = qstr(param);
    use->addAction("$" + p, this,
                   [this, node, name, p] { commit(node, name, Json(("$" + p).toStdString())); });
  }
  use->setEnabled(!use->isEmpty());
  b->setMenu(menu);
  return b;
}

QWidget* Inspector::withNote(QWidget* editor, QLabel* note, QToolButton* menu) {
  auto* box = new QWidget;
  auto* v = new QVBoxLayout(box);
  v->setContentsMargins(0, 0, 0, 4);
  v->setSpacing(1);
  auto* h = new QHBoxLayout;
  h->setSpacing(2);
  h->addWidget(editor, 1);
  if (menu) h->addWidget(menu);
  v->addLayout(h);
  if (note) {
    note->setWordWrap(true);
    note->setObjectName("paramNote");
    note->setForegroundRole(QPalette::PlaceholderText);
    QFont f = note->font();
    f.setPointSizeF(f.pointSizeF() * 0.9);
    note->setFont(f);
    v->addWidget(note);
  }
  return box;
}

void Inspector::clearRows() {
  rows_.clear();
  // The editor that committed may be on the stack below us, in its own event handler: the rows
  // leave the layout now and are deleted once control is back in the event loop.
  while (form_->rowCount() > 0) {
    const QFormLayout::TakeRowResult row = form_->takeRow(0);
    for (QLayoutItem* item : {row.labelItem, row.fieldItem}) {
      if (!item) continue;
      if (QWidget* w = item->widget()) {
        w->hide();
        for (QObject* o : w->findChildren<QObject*>()) o->disconnect(this);
        w->disconnect(this);
        w->deleteLater();
      }
      delete item;
    }
  }
}

void Inspector::scheduleRebuild() {
  if (rebuild_pending_) return;
  rebuild_pending_ = true;
  QTimer::singleShot(0, this, [this] {
    if (rebuild_pending_) rebuild();
  });
}

void Inspector::rebuild() {
  rebuild_pending_ = false;
  clearRows();
  setError({});
  if (node_.isEmpty()) {
    buildGraphRows();
    return;
  }
  const DocNode* n = doc_->node(node_);
  const NodeType* type = n ? doc_->nodeType(n->type) : nullptr;
  if (!n || !type) {
    title_->setText(tr("<b>%1</b>").arg(node_.toHtmlEscaped()));
    help_->setText(
        n ? tr("Unknown node type '%1': no composite or built-in type has this name.").arg(n->type)
          : QString());
    more_->hide();
    return;
  }
  buildNodeRows(*n, *type);
}

void Inspector::buildGraphRows() {
  title_->setText(tr("<b>Graph</b> %1").arg(doc_->name().toHtmlEscaped()));
  help_->setText(
      tr("Nothing selected: the graph's name, description and parameters. Node "
         "parameters refer to a graph parameter as \"$name\"."));
  more_->hide();
  auto* name = new QLineEdit(doc_->name());
  name->setObjectName("graph_name");
  connect(name, &QLineEdit::editingFinished, this,
          [this, name] { setGraphText("name", name->text()); });
  form_->addRow(tr("name"), name);
  rows_.insert(QStringLiteral("@name"), Row{name, nullptr, Kind::Text});
  auto* desc = new QPlainTextEdit(doc_->description());
  desc->setObjectName("graph_description");
  desc->setTabChangesFocus(true);
  desc->setMaximumHeight(110);
  desc->installEventFilter(this);
  form_->addRow(tr("description"), desc);
  rows_.insert(QStringLiteral("@description"), Row{desc, nullptr, Kind::Text});

  for (const auto& [pname, decl] : doc_->graphParams().items()) {
    const Json value = decl.is_object() ? decl.value("value", Json()) : decl;
    const QString n = qstr(pname);
    auto* e = new QLineEdit(asText(value));
    e->setObjectName("param_" + n);
    connect(e, &QLineEdit::editingFinished, this,
            [this, n, e] { commitGraphParam(n, fromText(e->text())); });
    auto* b = new QToolButton;
    b->setText(QStringLiteral("⋯"));
    b->setAutoRaise(true);
    b->setPopupMode(QToolButton::InstantPopup);
    auto* menu = new QMenu(b);
    menu->addAction(tr("Rename..."), this, [this, n] { renameGraphParam(n); });
    menu->addAction(tr("Remove"), this, [this, n] { removeGraphParam(n); });
    b->setMenu(menu);
    QString help = decl.is_object() ? qstr(decl.value("help", std::string())) : QString();
    QStringList users;
    for (const DocNode& node : doc_->nodes())
      for (const auto& [k, v] : node.params.items())
        if (v.is_string() && v.get<std::string>() == "$" + pname) users << node.id + "." + qstr(k);
    help += (help.isEmpty() ? "" : "\n") +
            (users.isEmpty() ? tr("used by no node") : tr("used by %1").arg(users.join(", ")));
    auto* note = new QLabel(help);
    form_->addRow(n, withNote(e, note, b));
    rows_.insert(n, Row{e, note, Kind::Text});
  }
  auto* add = new QToolButton;
  add->setObjectName("addGraphParam");
  add->setText(tr("Add parameter..."));
  connect(add, &QToolButton::clicked, this, [this] { addGraphParam(); });
  form_->addRow(add);
}

void Inspector::buildNodeRows(const DocNode& n, const NodeType& type) {
  title_->setText(tr("<b>%1</b> &nbsp;<i>%2</i> &nbsp;[%3]")
                      .arg(n.id.toHtmlEscaped(), n.type.toHtmlEscaped(),
                           qstr(type.info.category).toHtmlEscaped()));
  // The help's first sentence stays in view; the rest on demand, so that the parameters are
  // never below a long help text.
  const QString help = qstr(type.info.help);
  const QString brief = summary(help, kHelpSummaryChars);
  help_->setText(more_->isChecked() ? help : brief);
  more_->setVisible(brief != help);
  for (const ParamSpec& spec : type.params) {
    const bool is_set = n.params.contains(spec.name);
    const Json current = is_set ? n.params[spec.name] : spec.default_value;
    QString label = qstr(spec.name);
    if (spec.limits.required) label += " *";
    Row row;
    QWidget* e = editorFor(spec, current, n.id, row.kind);
    row.editor = e;
    row.note = new QLabel(noteText(spec, is_set));
    form_->addRow(label, withNote(e, row.note, paramMenu(n.id, spec)));
    rows_.insert(qstr(spec.name), row);
  }
  if (type.params.empty()) form_->addRow(new QLabel(tr("This node has no parameters.")));
}

bool Inspector::showValue(Row& row, const Json& value) {
  QWidget* w = row.editor.data();
  if (!w) return false;
  const bool reference = isReference(value);
  const QSignalBlocker block(w);
  switch (row.kind) {
    case Kind::Check:
      if (reference || !value.is_boolean()) return false;
      static_cast<QCheckBox*>(w)->setChecked(value.get<bool>());
      return true;
    case Kind::Choice:
      if (reference || !value.is_string()) return false;
      static_cast<QComboBox*>(w)->setCurrentText(qstr(value.get<std::string>()));
      return true;
    case Kind::Int:
      if (reference || !value.is_number()) return false;
      static_cast<QSpinBox*>(w)->setValue(static_cast<int>(value.get<double>()));
      return true;
    case Kind::Real:
      if (reference || !value.is_number()) return false;
      static_cast<QDoubleSpinBox*>(w)->setValue(value.get<double>());
      return true;
    case Kind::Text:
      if (auto* e = qobject_cast<QLineEdit*>(w)) {
        e->setText(asText(value));
        return true;
      }
      return false;
  }
  return false;
}

void Inspector::onParamChanged(const QString& id, const QString& name) {
  if (id != node_) return;
  const DocNode* n = doc_->node(id);
  const NodeType* type = n ? doc_->nodeType(n->type) : nullptr;
  const ParamSpec* spec = type ? type->param(name.toStdString()) : nullptr;
  auto it = rows_.find(name);
  if (!n || !spec || it == rows_.end()) {
    scheduleRebuild();
    return;
  }
  const bool is_set = n->params.contains(spec->name);
  const Json value = is_set ? n->params[spec->name] : spec->default_value;
  // A spin box that was a reference's line edit (or the reverse) needs another editor.
  const bool fits =
      (it->kind == Kind::Text) ==
      (isReference(value) || (spec->type->name != "bool" && spec->type->name != "int" &&
                              spec->type->name != "real" && spec->limits.choices.empty()));
  if (!fits || !showValue(*it, value)) {
    scheduleRebuild();
    return;
  }
  if (it->note) it->note->setText(noteText(*spec, is_set));
}

void Inspector::onGraphParamChanged(const QString& name) {
  if (!node_.isEmpty()) return;
  auto it = rows_.find(name);
  const Json& decl = doc_->graphParams().value(name.toStdString(), Json());
  if (it == rows_.end() || decl.is_null()) {
    scheduleRebuild();
    return;
  }
  const Json value = decl.is_object() ? decl.value("value", Json()) : decl;
  if (auto* e = qobject_cast<QLineEdit*>(it->editor.data())) {
    const QSignalBlocker block(e);
    e->setText(asText(value));
  }
}

void Inspector::setGraphText(const char* key, const QString& text) {
  const QString now = QString(key) == "name" ? doc_->name() : doc_->description();
  if (now == text) return;
  undo_->push(new SetInfoCommand(doc_, key, text));
}

QString Inspector::newParamNameProblem(const QString& name) const {
  static const QRegularExpression valid("^[A-Za-z_][A-Za-z0-9_]*$");
  if (!valid.match(name).hasMatch())
    return tr("'%1' is not a parameter name (a letter, then letters, digits or '_')").arg(name);
  if (doc_->graphParams().contains(name.toStdString()))
    return tr("the graph has a parameter '%1' already").arg(name);
  return {};
}

void Inspector::addGraphParam() {
  bool ok = false;
  const QString name = QInputDialog::getText(this, tr("Add graph parameter"),
                                             tr("Name (a letter, then letters, digits or '_'):"),
                                             QLineEdit::Normal, QString(), &ok);
  if (!ok) return;
  if (const QString why = newParamNameProblem(name); !why.isEmpty()) {
    setError(why);
    return;
  }
  const Json before = doc_->toJson();
  Json after = before;
  after["params"][name.toStdString()] = 0;
  undo_->push(
      new ReplaceDocumentCommand(doc_, before, after, tr("Add graph parameter %1").arg(name)));
}

void Inspector::renameGraphParam(const QString& name) {
  bool ok = false;
  const QString to = QInputDialog::getText(this, tr("Rename graph parameter"), tr("New name:"),
                                           QLineEdit::Normal, name, &ok);
  if (!ok || to == name) return;
  if (const QString why = newParamNameProblem(to); !why.isEmpty()) {
    setError(why);
    return;
  }
  const Json before = doc_->toJson();
  const Json after = renameGraphParameter(before, name.toStdString(), to.toStdString());
  undo_->push(new ReplaceDocumentCommand(doc_, before, after,
                                         tr("Rename graph parameter %1 to %2").arg(name, to)));
}

void Inspector::removeGraphParam(const QString& name) {
  const Json before = doc_->toJson();
  const Json after = removeGraphParameter(before, name.toStdString());
  undo_->push(
      new ReplaceDocumentCommand(doc_, before, after, tr("Remove graph parameter %1").arg(name)));
}

}  // namespace skygraph::app
