//! Names: those the generator keeps for itself, and those the components of a parameter take in
//! generated code.

use syn::spanned::Spanned;

use crate::error::SpecError;
use crate::model::Type;
use crate::parse::err_at;

type Result<T> = std::result::Result<T, SpecError>;

/// Names the generator uses itself, which entries may not take.
pub(crate) const RESERVED_ENTRY_NAMES: &[&str] =
    &["math", "table", "sv", "vs", "f32", "f64", "Some", "None"];

/// Names parameters may not take: generated code uses them (`Some` and `None` cannot be bound).
pub(crate) const RESERVED_PARAM_NAMES: &[&str] = &["math", "Some", "None"];

/// Whether an entry may not take `name`: the generator's own items, and its temporaries.
pub(crate) fn is_reserved_entry_name(name: &str) -> bool {
    RESERVED_ENTRY_NAMES.contains(&name) || is_temp_name(name)
}

/// Whether a parameter may not take `name`.
pub(crate) fn is_reserved_param_name(name: &str) -> bool {
    RESERVED_PARAM_NAMES.contains(&name) || is_temp_name(name)
}

/// An identifier of the spec as a name; raw identifiers (`r#fn`) are refused.
pub(crate) fn ident_name(file: &str, id: &syn::Ident) -> Result<String> {
    let s = id.to_string();
    if s.starts_with("r#") {
        return Err(err_at(
            file,
            id.span(),
            format!("raw identifier `{s}` is not allowed in a spec"),
        ));
    }
    Ok(s)
}

/// A type of the spec language, by name.
pub(crate) fn parse_type(file: &str, ty: &syn::Type) -> Result<Type> {
    if let syn::Type::Path(p) = ty {
        if p.qself.is_none() {
            if let Some(id) = p.path.get_ident() {
                if let Some(t) = Type::from_name(&id.to_string()) {
                    return Ok(t);
                }
            }
        }
    }
    Err(err_at(
        file,
        ty.span(),
        "unknown type: expected one of Scalar, Vec3, Row3, Quat, Mat3, Mat4, Bool",
    ))
}

/// The names a parameter's components get in generated code.
pub fn component_names(name: &str, ty: Type) -> Vec<String> {
    let suffixes: Vec<String> = match ty {
        Type::Scalar | Type::Bool => return vec![name.to_string()],
        Type::Vec3 | Type::Row3 => ["x", "y", "z"].iter().map(|s| s.to_string()).collect(),
        Type::Quat => ["s", "x", "y", "z"].iter().map(|s| s.to_string()).collect(),
        Type::Mat3 => (1..=3)
            .flat_map(|i| (1..=3).map(move |j| format!("{i}{j}")))
            .collect(),
        Type::Mat4 => {
            let c = ["s", "x", "y", "z"];
            c.iter()
                .flat_map(|i| c.iter().map(move |j| format!("{i}{j}")))
                .collect()
        }
    };
    suffixes.iter().map(|s| format!("{name}_{s}")).collect()
}

/// A name the generated code gives values (`t0`, `t1`, ..) or out-of-line arms (`cold0`, ..) of
/// its own.
fn is_temp_name(s: &str) -> bool {
    ["t", "cold"].iter().any(|p| {
        s.strip_prefix(p)
            .is_some_and(|n| !n.is_empty() && n.chars().all(|c| c.is_ascii_digit()))
    })
}
