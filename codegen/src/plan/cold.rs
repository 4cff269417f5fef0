//! `unlikely` arms outlined as cold functions: their parameters and results ([`Cold`]).

use std::collections::BTreeMap;

use quatspec_core::graph::{Id, Node};
use quatspec_core::hash::FastMap;

use super::{Cold, Name, PExpr, Planner, Region, ValType};

impl Planner<'_> {
    /// The function that the cold arm `body` (computing `outputs`) is outlined to, `#[cold]`
    /// and never inlined: the compiler then keeps the arm out of the hot path, and a loop over
    /// the enclosing function is not vectorized with both arms computed for every element
    /// (which cost normalize's loop twice the time of the plain calls). Its parameters are the
    /// names bound before the branch (`outer`) that the arm reads and the components of
    /// parameters it reads, in name order.
    pub(super) fn outline(
        &mut self,
        outputs: &[Id],
        body: &Region,
        outer: &FastMap<Id, Name>,
    ) -> Cold {
        let known: FastMap<&Name, Id> = outer.iter().map(|(id, n)| (n, *id)).collect();
        let mut params: BTreeMap<Name, ValType> = BTreeMap::new();
        body.walk(&mut |e| match e {
            PExpr::Var(n) => {
                if let Some(id) = known.get(n) {
                    params.insert(n.clone(), self.val_type(*id));
                }
            }
            PExpr::Input { name, .. } => {
                params.insert(name.clone(), ValType::Float);
            }
            _ => {}
        });
        let name = Name::from(format!("cold{}", self.cold_count));
        self.cold_count += 1;
        Cold {
            name,
            params: params.into_iter().collect(),
            results: outputs.iter().map(|o| self.val_type(*o)).collect(),
        }
    }

    /// Whether a node is a Bool (a comparison, a logical operation, a Bool constant or such a
    /// branch output) or a number.
    fn val_type(&self, id: Id) -> ValType {
        let bool = match self.g.node(id) {
            Node::BoolConst(_)
            | Node::Cmp(..)
            | Node::And(..)
            | Node::Or(..)
            | Node::Not(_)
            | Node::IsFinite(_) => true,
            Node::Proj(b, i) => match self.g.node(*b) {
                Node::Branch { then, .. } => return self.val_type(then[*i as usize]),
                _ => false,
            },
            _ => false,
        };
        if bool {
            ValType::Bool
        } else {
            ValType::Float
        }
    }
}
