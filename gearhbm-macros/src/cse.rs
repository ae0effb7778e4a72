//! CSE: hoisting. Every distinct product of periodic factors becomes a node computed
//! once (built left to right, so `a·b·c` reuses `a·b`); every `let`, the coefficient
//! series `X_p` of each derivative `x^(p)` and the known terms `R` are nodes too. The
//! matrix entries are then short linear forms in the coefficients of the `X_p`:
//!
//! `K_h = Σ_p P[X_p] D^p`, `rhs = [R_0, R_1c, R_1s, …]`,
//!
//! where `P[X]` projects `δ ↦ X δ` onto harmonics `0..N` and `D` is d/dτ.
//! Each node keeps only the harmonics its users need (demand propagated top-down).
//!
//! With a `parameter t`, each `X_p` and `R` is split by the power of `t` in its terms,
//! `X_p = Σ_e t^e X_{p,e}`, every node then free of `t`, and the entries carry `t^e`
//! explicitly: what does not depend on `t` can be computed once per set of inputs.

use std::collections::HashMap;

use crate::model::{
    Atom, Factor, Model, Monomial, Poly, Series, SeriesRef, Term, series_deriv, series_mul,
};
use crate::parse::Spec;

/// What a hoisted node is.
#[derive(Clone, Debug)]
pub enum NodeKind {
    /// product of two series (left is itself a product or a single factor)
    Product(SeriesRef, SeriesRef),
    /// a `let`
    Let,
    /// the part of the coefficient series of the `p`-th derivative of the unknown that
    /// multiplies `parameter^e` (`e = 0` without a parameter)
    Coef(u32, i32),
    /// the part of the known terms (moved to the right-hand side) that multiplies
    /// `parameter^e`
    Rhs(i32),
}

/// A term of a linear-combination node: `coef · scalars · series`.
#[derive(Clone, Debug)]
pub struct HTerm {
    pub coef: f64,
    pub scalars: Monomial,
    pub series: Option<SeriesRef>,
}

/// One hoisted series.
#[derive(Clone, Debug)]
pub struct Node {
    pub kind: NodeKind,
    pub terms: Vec<HTerm>,
    /// natural number of harmonics
    pub nat: usize,
    /// harmonics kept (`min(nat, demand)`)
    pub cap: usize,
    /// its coefficients as polynomials in earlier atoms
    pub series: Series,
    /// name in the formula text, e.g. `[k0*f0]`
    pub label: String,
    /// field name in generated code, e.g. `prod0_k0_f0`
    pub ident: String,
}

/// The balanced system, ready for code generation.
pub struct System {
    pub order: usize,
    pub input_harmonics: Vec<usize>,
    pub nodes: Vec<Node>,
    /// `K_h[r][c]` as polynomials in constants, π and node coefficients
    pub matrix: Vec<Vec<Poly>>,
    pub rhs: Vec<Poly>,
}

struct Builder<'a> {
    spec: &'a Spec,
    model: &'a Model,
    nodes: Vec<Node>,
    products: HashMap<(SeriesRef, SeriesRef), usize>,
    let_nodes: Vec<usize>,
}

fn sanitize(label: &str) -> String {
    label
        .chars()
        .map(|c| if c.is_alphanumeric() { c } else { '_' })
        .collect::<String>()
}

impl Builder<'_> {
    fn nat(&self, s: SeriesRef) -> usize {
        match s {
            SeriesRef::Input(i) => self.model.input_harmonics[i],
            SeriesRef::Node(j) => self.nodes[j].nat,
        }
    }
    fn label(&self, s: SeriesRef) -> String {
        match s {
            SeriesRef::Input(i) => self.spec.inputs[i].name.to_string(),
            SeriesRef::Node(j) => self.nodes[j].label.clone(),
        }
    }
    fn base(&self, f: Factor) -> SeriesRef {
        match f {
            Factor::Input(i) => SeriesRef::Input(i),
            Factor::Let(j) => SeriesRef::Node(self.let_nodes[j]),
        }
    }
    fn resolve(&mut self, factors: &[Factor]) -> Option<SeriesRef> {
        let (&last, prefix) = factors.split_last()?;
        let right = self.base(last);
        let Some(left) = self.resolve(prefix) else {
            return Some(right);
        };
        if let Some(&j) = self.products.get(&(left, right)) {
            return Some(SeriesRef::Node(j));
        }
        let inner = |l: String| l.trim_start_matches('[').trim_end_matches(']').to_string();
        let label = format!("[{}*{}]", inner(self.label(left)), self.label(right));
        let j = self.nodes.len();
        let ident = format!(
            "prod{j}_{}",
            sanitize(label.trim_start_matches('[').trim_end_matches(']'))
        );
        self.nodes.push(Node {
            kind: NodeKind::Product(left, right),
            terms: Vec::new(),
            nat: self.nat(left) + self.nat(right),
            cap: 0,
            series: Vec::new(),
            label,
            ident,
        });
        self.products.insert((left, right), j);
        Some(SeriesRef::Node(j))
    }
    fn linear(
        &mut self,
        kind: NodeKind,
        terms: &[Term],
        negate: bool,
        label: String,
        ident: String,
    ) -> usize {
        let mut hterms = Vec::new();
        for t in terms {
            let series = self.resolve(&t.factors);
            hterms.push(HTerm {
                coef: if negate { -t.coef } else { t.coef },
                scalars: t.scalars.clone(),
                series,
            });
        }
        let nat = hterms
            .iter()
            .map(|t| t.series.map_or(0, |s| self.nat(s)))
            .max()
            .unwrap_or(0);
        self.nodes.push(Node {
            kind,
            terms: hterms,
            nat,
            cap: 0,
            series: Vec::new(),
            label,
            ident,
        });
        self.nodes.len() - 1
    }
    fn atoms(&self, s: SeriesRef, cap: usize) -> Series {
        let h = cap.min(self.nat(s));
        (0..2 * h + 1)
            .map(|idx| match s {
                SeriesRef::Input(_) => Poly::atom(Atom::Coef(s, idx)),
                SeriesRef::Node(j) => {
                    if self.nodes[j].series.get(idx).is_none_or(Poly::is_zero) {
                        Poly::zero()
                    } else {
                        Poly::atom(Atom::Coef(s, idx))
                    }
                }
            })
            .collect()
    }
}

/// The power of constant `param` in `m`, and `m` without it.
fn split_power(m: &Monomial, param: Option<usize>) -> (i32, Monomial) {
    let Some(p) = param else {
        return (0, m.clone());
    };
    let e = m
        .iter()
        .find(|(a, _)| *a == Atom::Const(p))
        .map_or(0, |(_, e)| *e);
    let rest = m
        .iter()
        .filter(|(a, _)| *a != Atom::Const(p))
        .copied()
        .collect();
    (e, rest)
}

/// Suffix of a node split by the parameter's power `e`: `""`, `"m2"` (`t^-2`), `"p1"`.
fn power_suffix(e: i32) -> String {
    match e.cmp(&0) {
        std::cmp::Ordering::Equal => String::new(),
        std::cmp::Ordering::Less => format!("m{}", -e),
        std::cmp::Ordering::Greater => format!("p{e}"),
    }
}

/// `terms` grouped by the parameter's power, the parameter removed from the scalars;
/// ascending powers.
fn by_power(terms: &[Term], param: Option<usize>) -> Vec<(i32, Vec<Term>)> {
    let mut groups: std::collections::BTreeMap<i32, Vec<Term>> = Default::default();
    for t in terms {
        let (e, scalars) = split_power(&t.scalars, param);
        groups.entry(e).or_default().push(Term {
            scalars,
            ..t.clone()
        });
    }
    groups.into_iter().collect()
}

impl Builder<'_> {
    /// Phase 1: every `let` becomes a node.
    fn hoist_lets(&mut self) {
        for (j, terms) in self.model.lets.iter().enumerate() {
            let name = self.spec.lets[j].name.to_string();
            let id = self.linear(
                NodeKind::Let,
                terms,
                false,
                name.clone(),
                format!("let_{name}"),
            );
            self.let_nodes.push(id);
        }
    }

    /// Phase 2: the coefficient series `X_{p,e}` of each derivative and power of the
    /// parameter, demanded to harmonic `2N`; returns `(p, e, node)`.
    fn hoist_coefficients(&mut self) -> Vec<(u32, i32, usize)> {
        let n = self.model.order;
        let mut derivs: Vec<u32> = self.model.residual.iter().filter_map(|t| t.deriv).collect();
        derivs.sort();
        derivs.dedup();
        let mut out = Vec::new();
        for &p in &derivs {
            let terms: Vec<Term> = self
                .model
                .residual
                .iter()
                .filter(|t| t.deriv == Some(p))
                .cloned()
                .collect();
            for (e, group) in by_power(&terms, self.spec.parameter) {
                let sfx = power_suffix(e);
                let id = self.linear(
                    NodeKind::Coef(p, e),
                    &group,
                    false,
                    format!("X{p}{sfx}"),
                    format!("coef_d{p}{sfx}"),
                );
                self.nodes[id].cap = 2 * n;
                out.push((p, e, id));
            }
        }
        out
    }

    /// Phase 3: the known terms `R_e`, negated onto the right-hand side, demanded to
    /// harmonic `N`; returns `(e, node)`.
    fn hoist_rhs(&mut self) -> Vec<(i32, usize)> {
        let known: Vec<Term> = self
            .model
            .residual
            .iter()
            .filter(|t| t.deriv.is_none())
            .cloned()
            .collect();
        let mut out = Vec::new();
        for (e, group) in by_power(&known, self.spec.parameter) {
            let sfx = power_suffix(e);
            let id = self.linear(
                NodeKind::Rhs(e),
                &group,
                true,
                format!("R{sfx}"),
                format!("rhs{sfx}"),
            );
            self.nodes[id].cap = self.model.order;
            out.push((e, id));
        }
        out
    }

    /// Phase 4: demands propagated from users to their dependencies (reverse creation
    /// order), each node capped at its natural harmonics.
    fn propagate_demand(&mut self) {
        for j in (0..self.nodes.len()).rev() {
            let cap = self.nodes[j].cap.min(self.nodes[j].nat);
            self.nodes[j].cap = cap;
            let demand = |s: SeriesRef, need: usize, nodes: &mut Vec<Node>| {
                if let SeriesRef::Node(k) = s {
                    nodes[k].cap = nodes[k].cap.max(need);
                }
            };
            match self.nodes[j].kind.clone() {
                NodeKind::Product(l, r) => {
                    let (nl, nr) = (self.nat(l), self.nat(r));
                    demand(l, nl.min(cap + nr), &mut self.nodes);
                    demand(r, nr.min(cap + nl), &mut self.nodes);
                }
                _ => {
                    let refs: Vec<SeriesRef> = self.nodes[j]
                        .terms
                        .iter()
                        .filter_map(|t| t.series)
                        .collect();
                    for s in refs {
                        demand(s, cap, &mut self.nodes);
                    }
                }
            }
        }
    }

    /// Phase 5: every node's series, in creation order (dependencies first).
    fn compute_series(&mut self) {
        for j in 0..self.nodes.len() {
            let cap = self.nodes[j].cap;
            let series = match self.nodes[j].kind.clone() {
                NodeKind::Product(l, r) => {
                    let (nl, nr) = (self.nat(l), self.nat(r));
                    series_mul(
                        &self.atoms(l, nl.min(cap + nr)),
                        &self.atoms(r, nr.min(cap + nl)),
                        cap,
                    )
                }
                _ => {
                    let mut out = vec![Poly::zero(); 2 * cap + 1];
                    for t in self.nodes[j].terms.clone() {
                        let s = match t.series {
                            Some(s) => self.atoms(s, cap),
                            None => vec![Poly::constant(1.0)],
                        };
                        for (o, p) in out.iter_mut().zip(&s) {
                            o.add_scaled(&p.scale_mono(&t.scalars, t.coef), 1.0);
                        }
                    }
                    out
                }
            };
            self.nodes[j].series = series;
        }
    }

    /// `parameter^e` as a monomial (empty for `e = 0` or without a parameter).
    fn power(&self, e: i32) -> Monomial {
        match (self.spec.parameter, e) {
            (Some(p), e) if e != 0 => vec![(Atom::Const(p), e)],
            _ => Vec::new(),
        }
    }

    /// Phase 6: the balance, rows of `Σ_{p,e} t^e X_{p,e} · D^p δ` for harmonics `0..N`,
    /// split into the matrix (coefficients of the unknowns) and the right-hand side.
    fn balance(
        &self,
        coef_nodes: &[(u32, i32, usize)],
        rhs_nodes: &[(i32, usize)],
    ) -> (Vec<Vec<Poly>>, Vec<Poly>) {
        let n = self.model.order;
        let dim = 2 * n + 1;
        let unknown: Series = (0..dim).map(|c| Poly::atom(Atom::Unknown(c))).collect();
        let mut rows = vec![Poly::zero(); dim];
        for &(p, e, id) in coef_nodes {
            let mut d = unknown.clone();
            for _ in 0..p {
                d = series_deriv(&d);
            }
            let prod = series_mul(&self.atoms(SeriesRef::Node(id), 2 * n), &d, n);
            let t = self.power(e);
            for (r, q) in rows.iter_mut().zip(&prod) {
                r.add_scaled(&q.scale_mono(&t, 1.0), 1.0);
            }
        }
        let mut matrix = vec![vec![Poly::zero(); dim]; dim];
        for (r, row) in rows.iter().enumerate() {
            for (m, c) in &row.0 {
                let Some(pos) = m
                    .iter()
                    .position(|&(a, e)| matches!(a, Atom::Unknown(_)) && e == 1)
                else {
                    continue;
                };
                let Atom::Unknown(col) = m[pos].0 else {
                    continue;
                };
                let mut rest = m.clone();
                rest.remove(pos);
                matrix[r][col].add_term(rest, *c);
            }
        }
        let mut rhs = vec![Poly::zero(); dim];
        for &(e, id) in rhs_nodes {
            let t = self.power(e);
            for (r, q) in rhs.iter_mut().zip(self.atoms(SeriesRef::Node(id), n)) {
                r.add_scaled(&q.scale_mono(&t, 1.0), 1.0);
            }
        }
        (matrix, rhs)
    }
}

impl System {
    /// Hoist, propagate demands, compute every node's series and the balance.
    pub fn build(spec: &Spec, model: &Model) -> System {
        let mut b = Builder {
            spec,
            model,
            nodes: Vec::new(),
            products: HashMap::new(),
            let_nodes: Vec::new(),
        };
        b.hoist_lets();
        let coef_nodes = b.hoist_coefficients();
        let rhs_nodes = b.hoist_rhs();
        b.propagate_demand();
        b.compute_series();
        let (matrix, rhs) = b.balance(&coef_nodes, &rhs_nodes);
        System {
            order: model.order,
            input_harmonics: model.input_harmonics.clone(),
            nodes: b.nodes,
            matrix,
            rhs,
        }
    }

    /// Node series with products and lets substituted, in input coefficients.
    pub fn expanded(&self) -> Vec<Series> {
        let mut out: Vec<Series> = Vec::new();
        for node in &self.nodes {
            let s = node
                .series
                .iter()
                .map(|p| {
                    p.substitute(&|a| match a {
                        Atom::Coef(SeriesRef::Node(k), idx)
                            if matches!(
                                self.nodes[k].kind,
                                NodeKind::Product(..) | NodeKind::Let
                            ) =>
                        {
                            Some(out[k][idx].clone())
                        }
                        _ => None,
                    })
                })
                .collect();
            out.push(s);
        }
        out
    }
}
