//! The facts the check records in the model: row titles, which entries and claims are the
//! table's, claim texts, and the ties between definitions and implementations.

use quatspec_core::expand::{expand_body, expand_entry};
use quatspec_core::{parse_spec, project_spec, EntryKind, Layout, Spec};

fn spec(source: &str) -> Spec {
    parse_spec("test.qspec", source).unwrap_or_else(|e| panic!("{e}"))
}

fn entry<'s>(spec: &'s Spec, name: &str) -> &'s quatspec_core::Entry {
    spec.entry(name)
        .unwrap_or_else(|| panic!("no entry `{name}`"))
}

#[test]
fn a_row_gets_the_title_of_the_tables_row() {
    let s = spec("#[row(6)] pub fn f(x: Scalar) -> Scalar { x }\nfn g(x: Scalar) -> Scalar { x }");
    assert_eq!(entry(&s, "f").row_title, Some("Multiplication"));
    assert_eq!(entry(&s, "g").row, None);
    assert_eq!(entry(&s, "g").row_title, None);
}

#[test]
fn a_claim_is_the_tables_where_it_or_its_entry_reaches_a_literal_form() {
    let s = spec(
        "#[row(2)] #[literal] fn half_as_written(x: Scalar) -> Scalar { x / 2 }
         #[row(2)] pub fn half(x: Scalar) -> Scalar { 0.5 * x }
         fn twice(x: Scalar) -> Scalar { half_as_written(x) * 4 }
         #[equals(half_as_written(x))] fn by_literal(x: Scalar) -> Scalar { half(x) }
         #[equals(x)] fn through_helper(x: Scalar) -> Scalar { twice(x) / 2 }
         #[equals(x + x)] fn promise(x: Scalar) -> Scalar { 2 * x }",
    );
    assert!(entry(&s, "half_as_written").of_table);
    assert!(!entry(&s, "half").of_table);
    assert!(entry(&s, "twice").of_table);
    let claim = |name: &str| &entry(&s, name).claims[0];
    assert!(
        claim("by_literal").of_table,
        "the claim calls a literal form"
    );
    assert!(
        claim("through_helper").of_table,
        "the entry reaches one through a helper"
    );
    assert!(
        !claim("promise").of_table,
        "a promise of the generated code"
    );
    assert_eq!(claim("by_literal").text, "half_as_written(x)");
    assert_eq!(claim("promise").text, "x + x");
}

#[test]
fn an_implementation_is_what_the_function_and_its_callers_expand() {
    let s = spec(
        "#[row(4)] #[unit(v)] pub fn f(v: Vec3) -> Scalar { dot(v, v) }
         #[implements(f)] fn f_fast(v: Vec3) -> Scalar { v.x * v.x + (v.y * v.y + v.z * v.z) }
         pub fn g(v: Vec3) -> Scalar { f(v) + 1 }",
    );
    let (f, imp, g) = (s.index_of("f"), s.index_of("f_fast"), s.index_of("g"));
    let (f, imp, g) = (f.unwrap(), imp.unwrap(), g.unwrap());
    assert_eq!(s.entries[f].implementation, Some(imp));
    assert_eq!(s.entries[imp].implements, Some(f));
    assert_eq!(s.entries[imp].kind, EntryKind::Implementation);
    assert_eq!(s.entries[imp].row, Some(4), "the row is the definition's");
    assert_eq!(s.entries[imp].unit, vec![0], "so are the unit parameters");
    assert_eq!((s.effective(f), s.effective(g)), (imp, g));
    // The generated f and the body of f_fast are one graph; f's own body is another.
    let shape = |x: &quatspec_core::expand::Expanded| format!("{:?}", x.graph.nodes());
    let generated = expand_entry(&s, f, Layout::Sv);
    assert_eq!(shape(&generated), shape(&expand_body(&s, imp, Layout::Sv)));
    assert_ne!(shape(&generated), shape(&expand_body(&s, f, Layout::Sv)));
    // g calls f, which expands the implementation: its sum is paired as f_fast pairs it.
    let called = expand_entry(&s, g, Layout::Sv);
    let direct = spec("pub fn g(v: Vec3) -> Scalar { v.x * v.x + (v.y * v.y + v.z * v.z) + 1 }");
    assert_eq!(shape(&called), shape(&expand_entry(&direct, 0, Layout::Sv)));
}

#[test]
fn the_project_spec_records_its_facts() {
    let s = project_spec().unwrap_or_else(|e| panic!("{e}"));
    for e in &s.entries {
        assert_eq!(e.row_title.is_some(), e.row.is_some(), "{}", e.name);
        for c in &e.claims {
            assert!(!c.text.is_empty(), "{}", e.name);
        }
        if e.kind == EntryKind::Literal {
            assert!(e.of_table, "{}", e.name);
        }
    }
    let recovers = entry(&s, "from_rotation_matrix_recovers");
    assert!(
        recovers.claims[0].of_table,
        "it calls the table's row 9 as written"
    );
    assert!(!entry(&s, "mul_associative").claims[0].of_table);
}
