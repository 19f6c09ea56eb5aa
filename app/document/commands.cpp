#include "app/document/commands.h"

#include <algorithm>

namespace skygraph::app {

AddItemsCommand::AddItemsCommand(GraphDocument* doc, std::vector<DocNode> nodes,
                                 std::vector<DocLink> links, const QString& text)
    : doc_(doc), nodes_(std::move(nodes)), links_(std::move(links)) {
  setText(text);
}

void AddItemsCommand::redo() {
  for (const DocNode& n : nodes_) doc_->insertNode(n);
  for (const DocLink& l : links_) doc_->insertLink(l);
}

void AddItemsCommand::undo() {
  for (auto it = links_.rbegin(); it != links_.rend(); ++it) doc_->removeLink(*it);
  for (auto it = nodes_.rbegin(); it != nodes_.rend(); ++it) doc_->removeNode(it->id);
}

RemoveItemsCommand::RemoveItemsCommand(GraphDocument* doc, const QStringList& node_ids,
                                       const std::vector<DocLink>& links)
    : doc_(doc) {
  const auto& all = doc->links();
  for (size_t i = 0; i < all.size(); ++i) {
    const DocLink& l = all[i];
    bool touches = std::find(links.begin(), links.end(), l) != links.end();
    for (const QString& id : node_ids)
      touches = touches || l.from.startsWith(id + ".") || l.to.startsWith(id + ".");
    if (touches) links_.push_back({static_cast<int>(i), l});
  }
  for (const QString& id : node_ids) {
    const int i = doc->nodeIndex(id);
    if (i >= 0) nodes_.push_back({i, *doc->node(id)});
  }
  std::sort(nodes_.begin(), nodes_.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  setText(nodes_.empty() ? QObject::tr("Delete link") : QObject::tr("Delete"));
}

void RemoveItemsCommand::redo() {
  for (auto it = links_.rbegin(); it != links_.rend(); ++it) doc_->removeLink(it->second);
  for (auto it = nodes_.rbegin(); it != nodes_.rend(); ++it) doc_->removeNode(it->second.id);
}

void RemoveItemsCommand::undo() {
  // Back in their old places, in increasing order, so each index is right when it is used.
  for (const auto& [i, n] : nodes_) doc_->insertNode(n, i);
  for (const auto& [i, l] : links_) doc_->insertLink(l, i);
}

MoveNodesCommand::MoveNodesCommand(GraphDocument* doc, QStringList ids, std::vector<QPointF> from,
                                   std::vector<QPointF> to)
    : doc_(doc), ids_(std::move(ids)), from_(std::move(from)), to_(std::move(to)) {
  setText(QObject::tr("Move"));
}

void MoveNodesCommand::redo() {
  for (int i = 0; i < ids_.size(); ++i) doc_->moveNode(ids_[i], to_[static_cast<size_t>(i)]);
}

void MoveNodesCommand::undo() {
  for (int i = 0; i < ids_.size(); ++i) doc_->moveNode(ids_[i], from_[static_cast<size_t>(i)]);
}

bool MoveNodesCommand::mergeWith(const QUndoCommand* other) {
  const auto* o = static_cast<const MoveNodesCommand*>(other);
  if (o->ids_ != ids_) return false;
  to_ = o->to_;
  return true;
}

AddLinkCommand::AddLinkCommand(GraphDocument* doc, DocLink link) : doc_(doc), link_(std::move(link)) {
  setText(QObject::tr("Link %1 to %2").arg(link_.from, link_.to));
}

void AddLinkCommand::redo() { doc_->insertLink(link_); }
void AddLinkCommand::undo() { doc_->removeLink(link_); }

SetParamCommand::SetParamCommand(GraphDocument* doc, QString id, QString name, Json value)
    : doc_(doc), id_(std::move(id)), name_(std::move(name)), new_(std::move(value)) {
  const DocNode* n = doc->node(id_);
  const std::string key = name_.toStdString();
  old_ = n && n->params.contains(key) ? n->params[key] : Json();
  setText(QObject::tr("Set %1.%2").arg(id_, name_));
}

void SetParamCommand::redo() { doc_->setParam(id_, name_, new_); }
void SetParamCommand::undo() { doc_->setParam(id_, name_, old_); }

SetGraphParamCommand::SetGraphParamCommand(GraphDocument* doc, QString name, Json value)
    : doc_(doc), name_(std::move(name)), new_(std::move(value)) {
  const Json& p = doc->graphParams();
  const std::string key = name_.toStdString();
  if (p.contains(key)) old_ = p[key].is_object() ? p[key].value("value", Json()) : p[key];
  setText(QObject::tr("Set graph parameter %1").arg(name_));
}

void SetGraphParamCommand::redo() { doc_->setGraphParam(name_, new_); }
void SetGraphParamCommand::undo() { doc_->setGraphParam(name_, old_); }

SetInfoCommand::SetInfoCommand(GraphDocument* doc, QString key, QString value)
    : doc_(doc), key_(std::move(key)), new_(std::move(value)) {
  old_ = key_ == "name" ? doc->name() : doc->description();
  setText(QObject::tr("Set the graph's %1").arg(key_));
}

void SetInfoCommand::redo() {
  doc_->setInfo(key_, new_);
}
void SetInfoCommand::undo() {
  doc_->setInfo(key_, old_);
}

ReplaceDocumentCommand::ReplaceDocumentCommand(GraphDocument* doc, Json before, Json after,
                                               const QString& text)
    : doc_(doc), before_(std::move(before)), after_(std::move(after)) {
  setText(text);
}

void ReplaceDocumentCommand::redo() { doc_->replace(after_); }
void ReplaceDocumentCommand::undo() { doc_->replace(before_); }

RenameNodeCommand::RenameNodeCommand(GraphDocument* doc, QString old_id, QString new_id)
    : doc_(doc), old_(std::move(old_id)), new_(std::move(new_id)) {
  setText(QObject::tr("Rename %1 to %2").arg(old_, new_));
}

void RenameNodeCommand::redo() { doc_->renameNode(old_, new_); }
void RenameNodeCommand::undo() { doc_->renameNode(new_, old_); }

}  // namespace skygraph::app
