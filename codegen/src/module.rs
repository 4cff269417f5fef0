//! Module assembly: the entries a module holds ([`Selection`]), in order, with the `math`
//! module they call and the `table` module of literal forms.

use std::collections::BTreeSet;

use quatspec_core::model::{Entry, EntryKind, Func};

use crate::function::{function_from, EntryGraphs};
use crate::{ast, batch, docs, math, Job, OpCount, Selection};

/// The syntax tree of a module's body, and its functions' operation counts, with the
/// expansions of the layout's entries by index (`graphs`), filled as they are first needed.
pub(crate) fn tree(
    job: &Job,
    graphs: &mut Vec<Option<EntryGraphs>>,
) -> (syn::File, Vec<(String, OpCount)>) {
    let Job {
        spec,
        layout,
        scalar,
        backend,
        selection,
        ..
    } = *job;
    graphs.resize_with(spec.entries.len(), || None);
    let mut funcs: BTreeSet<Func> = BTreeSet::new();
    let mut items: Vec<syn::Item> = Vec::new();
    let mut table_items: Vec<syn::Item> = Vec::new();
    let mut table_funcs = false;
    let mut summary = Vec::new();
    for (i, e) in spec.entries.iter().enumerate() {
        if !selection.holds(e) {
            continue;
        }
        let entry_graphs = graphs[i].get_or_insert_with(|| EntryGraphs::of(spec, i, layout));
        let lanes = !selection.scalar_only;
        let accuracy = job.accuracy;
        for f in function_from(spec, i, layout, scalar, accuracy, lanes, entry_graphs) {
            if e.kind == EntryKind::Public && f.name != e.name && !selection.names(&f.name) {
                continue;
            }
            funcs.extend(f.funcs.iter().copied());
            summary.push((f.name.clone(), f.ops));
            if e.kind == EntryKind::Literal {
                table_funcs |= !f.funcs.is_empty();
                table_items.push(f.item);
            } else {
                items.push(f.item);
            }
        }
    }
    if selection.batch {
        let names: Vec<String> = summary
            .iter()
            .map(|(n, _): &(String, OpCount)| n.clone())
            .collect();
        items.extend(batch::items(spec, layout, scalar, backend, &names, graphs));
    }
    let mut file_items: Vec<syn::Item> =
        math::module(&funcs, scalar, backend).into_iter().collect();
    file_items.extend(items);
    if !table_items.is_empty() {
        let mut content = Vec::new();
        if table_funcs {
            content.push(ast::item_use(&["super", "math"], false));
        }
        content.extend(table_items);
        let doc = docs::TABLE_MODULE
            .iter()
            .map(|l| ast::doc(&format!(" {l}")))
            .collect();
        file_items.push(ast::item_mod(doc, true, "table", content));
    }
    let file = syn::File {
        shebang: None,
        attrs: Vec::new(),
        items: file_items,
    };
    (file, summary)
}

impl Selection {
    /// Whether the module holds entry `e`'s function: a public entry's where its name, its
    /// checked variant's or its function with Jacobians' is selected, a literal form's where
    /// the table is.
    pub(crate) fn holds(&self, e: &Entry) -> bool {
        match e.kind {
            EntryKind::Public => {
                let jacobians = !e.jacobians.is_empty()
                    && self.names(&quatspec_core::check::jacobians_name(
                        &e.name,
                        e.jacobians.len(),
                    ));
                self.names(&e.name)
                    || e.checked.as_ref().is_some_and(|c| self.names(&c.name))
                    || jacobians
            }
            EntryKind::Literal => self.table,
            _ => false,
        }
    }

    /// Whether the function `name` is selected (all are, without a list). A checked variant
    /// comes only when it is selected; its base always comes with it.
    pub(crate) fn names(&self, name: &str) -> bool {
        self.functions
            .as_ref()
            .is_none_or(|names| names.iter().any(|n| n == name))
    }
}
