//! Codegen: the generated type, its per-block assembly functions, the fixed-size
//! solver call and the formula text. Every path into the runtime goes through the
//! crate path passed by `gearhbm_core::hbm_system!` (`$crate::private::…`), so the code
//! compiles in `no_std` crates, in `gearhbm-core` itself and under a renamed dependency.

use std::fmt::Write;

use proc_macro2::{Literal, TokenStream};
use quote::{format_ident, quote};

use crate::cse::{NodeKind, System};
use crate::model::{Atom, Monomial, Poly, SeriesRef};
use crate::parse::Spec;

fn coef_name(label: &str, idx: usize) -> String {
    if idx == 0 {
        format!("A_{label}_0")
    } else if idx % 2 == 1 {
        format!("A_{label}_{}", idx.div_ceil(2))
    } else {
        format!("B_{label}_{}", idx / 2)
    }
}

struct Names<'a> {
    spec: &'a Spec,
    system: &'a System,
}

impl Names<'_> {
    fn atom_text(&self, a: Atom) -> String {
        match a {
            Atom::Const(c) => self.spec.constants[c].to_string(),
            Atom::Pi => "pi".into(),
            Atom::Coef(SeriesRef::Input(i), idx) => {
                coef_name(&self.spec.inputs[i].name.to_string(), idx)
            }
            Atom::Coef(SeriesRef::Node(j), idx) => coef_name(&self.system.nodes[j].label, idx),
            Atom::Unknown(c) => format!("u{c}"),
        }
    }

    fn atom_tokens(&self, a: Atom) -> TokenStream {
        match a {
            Atom::Const(c) => {
                let name = &self.spec.constants[c];
                quote!(self.#name)
            }
            Atom::Pi => quote!(PI),
            Atom::Coef(SeriesRef::Input(i), idx) => {
                let name = &self.spec.inputs[i].name;
                let idx = Literal::usize_unsuffixed(idx);
                quote!(self.#name[#idx])
            }
            Atom::Coef(SeriesRef::Node(j), idx) => {
                let name = format_ident!("{}", self.system.nodes[j].ident);
                let idx = Literal::usize_unsuffixed(idx);
                quote!(h.#name[#idx])
            }
            Atom::Unknown(c) => {
                let idx = Literal::usize_unsuffixed(c);
                quote!(x[#idx])
            }
        }
    }

    /// `|c|·num/den` as text (sign handled by the caller).
    fn term_text(&self, m: &Monomial, c: f64) -> String {
        let mut num: Vec<String> = Vec::new();
        let mut den: Vec<String> = Vec::new();
        if c.abs() != 1.0 {
            num.push(format!("{}", c.abs()));
        }
        for &(a, e) in m {
            let s = self.atom_text(a);
            let s = if e.abs() == 1 {
                s
            } else {
                format!("{s}^{}", e.abs())
            };
            if e > 0 { num.push(s) } else { den.push(s) }
        }
        let mut out = if num.is_empty() {
            "1".to_string()
        } else {
            num.join("*")
        };
        match den.len() {
            0 => {}
            1 => write!(out, "/{}", den[0]).unwrap_or(()),
            _ => write!(out, "/({})", den.join("*")).unwrap_or(()),
        }
        out
    }

    fn poly_text(&self, p: &Poly) -> String {
        if p.is_zero() {
            return "0".into();
        }
        let mut out = String::new();
        for (i, (m, c)) in p.0.iter().enumerate() {
            let t = self.term_text(m, *c);
            match (i, *c < 0.0) {
                (0, false) => out.push_str(&t),
                (0, true) => write!(out, "-{t}").unwrap_or(()),
                (_, false) => write!(out, " + {t}").unwrap_or(()),
                (_, true) => write!(out, " - {t}").unwrap_or(()),
            }
        }
        out
    }

    fn term_tokens(&self, m: &Monomial, c: f64) -> TokenStream {
        let mut num: Vec<TokenStream> = Vec::new();
        let mut den: Vec<TokenStream> = Vec::new();
        if c.abs() != 1.0 {
            let lit = Literal::f64_unsuffixed(c.abs());
            num.push(quote!(#lit));
        }
        for &(a, e) in m {
            let t = self.atom_tokens(a);
            for _ in 0..e.abs() {
                if e > 0 {
                    num.push(t.clone())
                } else {
                    den.push(t.clone())
                }
            }
        }
        let num = if num.is_empty() {
            quote!(1.0)
        } else {
            join_mul(&num)
        };
        match den.len() {
            0 => num,
            1 => {
                let d = &den[0];
                quote!(#num / #d)
            }
            _ => {
                let d = join_mul(&den);
                quote!(#num / (#d))
            }
        }
    }

    fn poly_tokens(&self, p: &Poly) -> TokenStream {
        if p.is_zero() {
            return quote!(0.0);
        }
        let mut out = TokenStream::new();
        for (i, (m, c)) in p.0.iter().enumerate() {
            let t = self.term_tokens(m, *c);
            out.extend(match (i, *c < 0.0) {
                (0, false) => t,
                (0, true) => quote!(-#t),
                (_, false) => quote!(+ #t),
                (_, true) => quote!(- #t),
            });
        }
        out
    }
}

/// Join factors with `*`.
fn join_mul(factors: &[TokenStream]) -> TokenStream {
    let mut out = TokenStream::new();
    for (i, f) in factors.iter().enumerate() {
        if i > 0 {
            out.extend(quote!(*));
        }
        out.extend(f.clone());
    }
    out
}

fn uses_pi(p: &Poly) -> bool {
    p.0.keys().any(|m| m.iter().any(|&(a, _)| a == Atom::Pi))
}

/// The formula text: hoisted nodes, matrix entries and right-hand side.
pub fn formulas(spec: &Spec, system: &System) -> String {
    let names = Names { spec, system };
    let n = system.order;
    let dim = 2 * n + 1;
    let mut t = String::new();
    let name = spec
        .name
        .as_ref()
        .map(|i| i.to_string())
        .unwrap_or_default();
    let unknown = spec
        .unknown
        .as_ref()
        .map(|i| i.to_string())
        .unwrap_or_default();
    let basis: Vec<String> = (0..dim).map(|i| coef_name(&unknown, i)).collect();
    let _ = writeln!(
        t,
        "hbm_system! {name}: N = {n}, unknown {unknown}, basis [{}]",
        basis.join(", ")
    );
    let inputs: Vec<String> = spec
        .inputs
        .iter()
        .zip(&system.input_harmonics)
        .map(|(i, h)| format!("{}[{h}]", i.name))
        .collect();
    let _ = writeln!(t, "inputs: {}", inputs.join(", "));
    let consts: Vec<String> = spec.constants.iter().map(|c| c.to_string()).collect();
    let _ = writeln!(t, "constants: {}", consts.join(", "));
    let expanded = spec.expanded_text.then(|| system.expanded());
    for (j, node) in system.nodes.iter().enumerate() {
        let what = match &node.kind {
            NodeKind::Product(..) => "product".to_string(),
            NodeKind::Let => "let".to_string(),
            NodeKind::Coef(0, e) => format!("coefficient of {unknown}{}", times_power(spec, *e)),
            NodeKind::Coef(p, e) => {
                format!("coefficient of d^{p}({unknown}){}", times_power(spec, *e))
            }
            NodeKind::Rhs(e) => format!(
                "known terms, moved to the right-hand side{}",
                times_power(spec, *e)
            ),
        };
        let _ = writeln!(t, "\n{} = {what}, harmonics 0..{}:", node.label, node.cap);
        let series = match (&expanded, &node.kind) {
            (Some(e), NodeKind::Coef(..) | NodeKind::Rhs(_)) => &e[j],
            _ => &node.series,
        };
        for (idx, p) in series.iter().enumerate() {
            if !p.is_zero() {
                let _ = writeln!(
                    t,
                    "  {} = {}",
                    coef_name(&node.label, idx),
                    names.poly_text(p)
                );
            }
        }
    }
    let _ = writeln!(
        t,
        "\nK_h (row, column; rows: mean, cos, sin coefficients of harmonics 0..{n}):"
    );
    for (r, row) in system.matrix.iter().enumerate() {
        for (c, p) in row.iter().enumerate() {
            if !p.is_zero() {
                let _ = writeln!(t, "  K_h[{r}][{c}] = {}", names.poly_text(p));
            }
        }
    }
    let _ = writeln!(t, "\nright-hand side:");
    for (r, p) in system.rhs.iter().enumerate() {
        if !p.is_zero() {
            let _ = writeln!(t, "  rhs[{r}] = {}", names.poly_text(p));
        }
    }
    t
}

/// `", times t^e"` for a node split by the parameter's power (empty for `e = 0`).
fn times_power(spec: &Spec, e: i32) -> String {
    match spec.parameter {
        Some(p) if e != 0 => format!(", times {}^{e}", spec.constants[p]),
        _ => String::new(),
    }
}

fn basis_text(h: usize) -> String {
    match h {
        0 => "[A_0]".into(),
        1 => "[A_0, A_1, B_1]".into(),
        2 => "[A_0, A_1, B_1, A_2, B_2]".into(),
        _ => format!("[A_0, A_1, B_1, …, A_{h}, B_{h}]"),
    }
}

fn rows_of(m: usize) -> Vec<usize> {
    if m == 0 {
        vec![0]
    } else {
        vec![2 * m - 1, 2 * m]
    }
}

/// The generated type's fields (inputs, then constants) and their zero values.
fn struct_fields(spec: &Spec, system: &System) -> (Vec<TokenStream>, Vec<TokenStream>) {
    let mut fields = Vec::new();
    let mut zero = Vec::new();
    for (inp, &h) in spec.inputs.iter().zip(&system.input_harmonics) {
        let name = &inp.name;
        let len = Literal::usize_unsuffixed(2 * h + 1);
        let doc = format!(
            " Periodic input `{name}(τ)`: Fourier coefficients `{}` of \
             `A_0 + Σ (A_n cos 2πnτ + B_n sin 2πnτ)`.",
            basis_text(h)
        );
        fields.push(quote!(#[doc = #doc] pub #name: [f64; #len]));
        zero.push(quote!(#name: [0.0; #len]));
    }
    for (i, c) in spec.constants.iter().enumerate() {
        let doc = if spec.parameter == Some(i) {
            format!(" Parameter `{c}` (varies per solve; see `prepare`).")
        } else {
            format!(" Constant `{c}`.")
        };
        fields.push(quote!(#[doc = #doc] pub #c: f64));
        zero.push(quote!(#c: 0.0));
    }
    (fields, zero)
}

/// `const PI` when any of `polys` uses π.
fn pi_const<'p>(mut polys: impl Iterator<Item = &'p Poly>) -> Option<TokenStream> {
    polys.any(uses_pi).then(|| {
        quote!(
            const PI: f64 = ::core::f64::consts::PI;
        )
    })
}

/// The hoisted series: the `Hoisted` fields, their zeros, the calls filling them and one
/// function per node.
struct HoistItems {
    fields: Vec<TokenStream>,
    zero: Vec<TokenStream>,
    calls: Vec<TokenStream>,
    fns: Vec<TokenStream>,
}

fn hoist_items(names: &Names<'_>, system: &System) -> HoistItems {
    let mut items = HoistItems {
        fields: Vec::new(),
        zero: Vec::new(),
        calls: Vec::new(),
        fns: Vec::new(),
    };
    for node in &system.nodes {
        let ident = format_ident!("{}", node.ident);
        let fname = format_ident!("hoist_{}", node.ident);
        let len = Literal::usize_unsuffixed(node.series.len());
        items.fields.push(quote!(#ident: [f64; #len]));
        items.zero.push(quote!(#ident: [0.0; #len]));
        items.calls.push(quote!(h.#ident = self.#fname(&h);));
        let entries: Vec<TokenStream> = node.series.iter().map(|p| names.poly_tokens(p)).collect();
        let pi = pi_const(node.series.iter());
        let doc = format!(
            " Coefficients of `{}` (harmonics 0..{}).",
            node.label, node.cap
        );
        items.fns.push(quote! {
            #[doc = #doc]
            #[inline]
            fn #fname(&self, h: &Hoisted) -> [f64; #len] {
                #pi
                [#(#entries),*]
            }
        });
    }
    items
}

/// One function per non-zero `2×2` (or `1×n`, `n×1`) block of harmonics of `matrix`,
/// named `{prefix}_{m}_{k}`, and the calls placing each block into `target`.
fn block_items(
    names: &Names<'_>,
    krate: &TokenStream,
    matrix: &[Vec<Poly>],
    prefix: &str,
    target: &TokenStream,
) -> (Vec<TokenStream>, Vec<TokenStream>) {
    let n = (matrix.len() - 1) / 2;
    let mut fns = Vec::new();
    let mut calls = Vec::new();
    for m in 0..=n {
        for k in 0..=n {
            let (rows, cols) = (rows_of(m), rows_of(k));
            let entries: Vec<&Poly> = rows
                .iter()
                .flat_map(|&r| cols.iter().map(move |&c| &matrix[r][c]))
                .collect();
            if entries.iter().all(|p| p.is_zero()) {
                continue;
            }
            let pi = pi_const(entries.iter().copied());
            let row_tokens: Vec<TokenStream> = rows
                .iter()
                .map(|&r| {
                    let e: Vec<TokenStream> = cols
                        .iter()
                        .map(|&c| names.poly_tokens(&matrix[r][c]))
                        .collect();
                    quote!([#(#e),*])
                })
                .collect();
            let fname = format_ident!("{prefix}_{m}_{k}");
            let (nr, nc) = (
                Literal::usize_unsuffixed(rows.len()),
                Literal::usize_unsuffixed(cols.len()),
            );
            let doc = format!(
                " Block of `K_h`: rows of harmonic {m} (equations), columns of harmonic {k} (unknowns)."
            );
            fns.push(quote! {
                #[doc = #doc]
                #[inline]
                fn #fname(&self, h: &Hoisted) -> [[f64; #nc]; #nr] {
                    #pi
                    [#(#row_tokens),*]
                }
            });
            let (r0, c0) = (
                Literal::usize_unsuffixed(rows[0]),
                Literal::usize_unsuffixed(cols[0]),
            );
            calls.push(quote!(#krate::private::place_block(#target, #r0, #c0, &self.#fname(&h));));
        }
    }
    (fns, calls)
}

/// `rhs` as one function named `fname`.
fn rhs_fn(names: &Names<'_>, rhs: &[Poly], fname: &syn::Ident, doc: &str) -> TokenStream {
    let entries: Vec<TokenStream> = rhs.iter().map(|p| names.poly_tokens(p)).collect();
    let pi = pi_const(rhs.iter());
    let dim = Literal::usize_unsuffixed(rhs.len());
    quote! {
        #[doc = #doc]
        #[inline]
        fn #fname(&self, h: &Hoisted) -> [f64; #dim] {
            #pi
            [#(#entries),*]
        }
    }
}

/// `poly` split by the power of constant `param`: `{e: coefficient of param^e}`.
fn split_by_power(poly: &Poly, param: usize) -> std::collections::BTreeMap<i32, Poly> {
    let mut out: std::collections::BTreeMap<i32, Poly> = Default::default();
    for (m, c) in &poly.0 {
        let e = m
            .iter()
            .find(|(a, _)| *a == Atom::Const(param))
            .map_or(0, |(_, e)| *e);
        let rest: Monomial = m
            .iter()
            .filter(|(a, _)| *a != Atom::Const(param))
            .copied()
            .collect();
        out.entry(e).or_default().add_term(rest, *c);
    }
    out
}

/// `t^e` as an expression in `t` (multiplications only: `powi` is not in `core`).
fn power_tokens(e: i32) -> TokenStream {
    let factors: Vec<TokenStream> = (0..e.unsigned_abs()).map(|_| quote!(t)).collect();
    match e.cmp(&0) {
        std::cmp::Ordering::Equal => quote!(1.0),
        std::cmp::Ordering::Greater => join_mul(&factors),
        std::cmp::Ordering::Less if factors.len() == 1 => quote!(1.0 / t),
        std::cmp::Ordering::Less => {
            let d = join_mul(&factors);
            quote!(1.0 / (#d))
        }
    }
}

/// With a `parameter t`: `{Name}Prepared` holding `K_h = Σ_e t^e M_e` and
/// `rhs = Σ_e t^e r_e` (the `M_e`, `r_e` computed once by `prepare`), whose per-solve
/// work is only the scaled sum and the LU.
/// The generated solves' LU call on `matrix` and `rhs` (`rhs` becomes `Δ`), with the
/// runtime's own rule for the padded row width rather than a copy of it.
fn padded_lu_call(krate: &TokenStream, dim_lit: &Literal) -> TokenStream {
    quote! {
        #krate::private::lu_solve_padded::<#dim_lit, { #krate::private::padded_width(#dim_lit) }>(&matrix, &mut rhs)?;
    }
}

fn prepared_items(
    names: &Names<'_>,
    spec: &Spec,
    system: &System,
    name: &syn::Ident,
) -> (TokenStream, TokenStream) {
    let Some(param) = spec.parameter else {
        return (TokenStream::new(), TokenStream::new());
    };
    let krate = &spec.krate;
    let vis = &spec.vis;
    let dim = system.rhs.len();
    let dim_lit = Literal::usize_unsuffixed(dim);
    let lu_call = padded_lu_call(krate, &dim_lit);
    let split_m: Vec<Vec<std::collections::BTreeMap<i32, Poly>>> = system
        .matrix
        .iter()
        .map(|row| row.iter().map(|p| split_by_power(p, param)).collect())
        .collect();
    let split_r: Vec<std::collections::BTreeMap<i32, Poly>> = system
        .rhs
        .iter()
        .map(|p| split_by_power(p, param))
        .collect();
    let mut powers: Vec<i32> = split_m
        .iter()
        .flatten()
        .chain(&split_r)
        .flat_map(|m| m.keys().copied())
        .collect();
    powers.sort();
    powers.dedup();
    if powers.is_empty() {
        powers.push(0);
    }
    let ne = Literal::usize_unsuffixed(powers.len());
    let pname = format_ident!("{}Prepared", name);
    let mut fns = Vec::new();
    let mut fill = Vec::new();
    for (i, &e) in powers.iter().enumerate() {
        let mat: Vec<Vec<Poly>> = split_m
            .iter()
            .map(|row| {
                row.iter()
                    .map(|m| m.get(&e).cloned().unwrap_or_default())
                    .collect()
            })
            .collect();
        let idx = Literal::usize_unsuffixed(i);
        let target = quote!(&mut p.matrices[#idx]);
        let sfx = power_suffix_text(e);
        let (bf, bc) = block_items(names, krate, &mat, &format!("prepared{sfx}"), &target);
        fns.extend(bf);
        fill.extend(bc);
        let rhs: Vec<Poly> = split_r
            .iter()
            .map(|m| m.get(&e).cloned().unwrap_or_default())
            .collect();
        if rhs.iter().any(|p| !p.is_zero()) {
            let f = format_ident!("prepared{sfx}_rhs");
            fns.push(rhs_fn(
                names,
                &rhs,
                &f,
                " Right-hand side: the part of this power of the parameter.",
            ));
            fill.push(quote!(p.rhs[#idx] = self.#f(&h);));
        }
    }
    let t = &spec.constants[param];
    let scales: Vec<TokenStream> = powers.iter().map(|&e| power_tokens(e)).collect();
    // entry (r, c) = Σ over the powers present in it of s[i] · part[i][r][c]
    let sum_of =
        |parts: &std::collections::BTreeMap<i32, Poly>, at: TokenStream, store: TokenStream| {
            let terms: Vec<TokenStream> = powers
                .iter()
                .enumerate()
                .filter(|(_, e)| parts.get(e).is_some_and(|p| !p.is_zero()))
                .map(|(i, &e)| {
                    let i = Literal::usize_unsuffixed(i);
                    if e == 0 {
                        quote!(self.#store[#i]#at)
                    } else {
                        quote!(s[#i] * self.#store[#i]#at)
                    }
                })
                .collect();
            if terms.is_empty() {
                quote!(0.0)
            } else {
                let mut out = TokenStream::new();
                for (j, term) in terms.iter().enumerate() {
                    if j > 0 {
                        out.extend(quote!(+));
                    }
                    out.extend(term.clone());
                }
                out
            }
        };
    let mut sums = Vec::new();
    for (r, row) in split_m.iter().enumerate() {
        let rl = Literal::usize_unsuffixed(r);
        for (c, parts) in row.iter().enumerate() {
            let cl = Literal::usize_unsuffixed(c);
            let v = sum_of(parts, quote!([#rl][#cl]), quote!(matrices));
            sums.push(quote!(matrix[#rl][#cl] = #v;));
        }
        let v = sum_of(&split_r[r], quote!([#rl]), quote!(rhs));
        sums.push(quote!(rhs[#rl] = #v;));
    }
    let powers_lit: Vec<Literal> = powers.iter().map(|&e| Literal::i32_unsuffixed(e)).collect();
    let pdoc = format!(
        " `{name}` with everything that does not depend on the parameter `{t}` computed \
         once: `K_h({t}) = Σ_e {t}^e M_e` and `rhs({t}) = Σ_e {t}^e r_e` for the powers \
         [`Self::POWERS`]. Per solve only the scaled sum and the LU remain."
    );
    let ty = quote! {
        #[doc = #pdoc]
        #[derive(Clone, Copy, Debug, PartialEq)]
        #vis struct #pname {
            matrices: [[[f64; #dim_lit]; #dim_lit]; #ne],
            rhs: [[f64; #dim_lit]; #ne],
        }
    };
    let prepare_doc = format!(
        " The parts of `K_h` and the right-hand side per power of the parameter `{t}` (its \
         field is ignored): the speed-independent work, done once."
    );
    let imp = quote! {
        impl #name {
            #[doc = #prepare_doc]
            pub fn prepare(&self) -> #pname {
                let h = self.hoist();
                let mut p = #pname {
                    matrices: [[[0.0; #dim_lit]; #dim_lit]; #ne],
                    rhs: [[0.0; #dim_lit]; #ne],
                };
                #(#fill)*
                p
            }

            #(#fns)*
        }

        impl #pname {
            /// Powers `e` of the parameter, one per stored part.
            pub const POWERS: [i32; #ne] = [#(#powers_lit),*];

            /// `K_h` and the right-hand side at parameter value `t`: per entry the sum of
            /// its non-zero parts only (the pattern is known when generating).
            pub fn assemble(&self, t: f64, matrix: &mut [[f64; #dim_lit]; #dim_lit], rhs: &mut [f64; #dim_lit]) {
                let s: [f64; #ne] = [#(#scales),*];
                #(#sums)*
            }

            /// Solve `K_h Δ = rhs` at parameter value `t` (fixed-size LU with partial
            /// pivoting, no allocation); a singular `K_h` is an error.
            pub fn solve(&self, t: f64) -> ::core::result::Result<[f64; #dim_lit], #krate::private::SingularMatrix> {
                let mut matrix = [[0.0; #dim_lit]; #dim_lit];
                let mut rhs = [0.0; #dim_lit];
                self.assemble(t, &mut matrix, &mut rhs);
                #lu_call
                ::core::result::Result::Ok(rhs)
            }
        }
    };
    (ty, imp)
}

/// Suffix of the prepared block functions of power `e`: `_t0`, `_tm1`, `_tp2`.
fn power_suffix_text(e: i32) -> String {
    match e.cmp(&0) {
        std::cmp::Ordering::Less => format!("_tm{}", -e),
        _ => format!("_t{e}"),
    }
}

/// Generate the type and its implementation.
pub fn generate(spec: &Spec, system: &System) -> TokenStream {
    let names = Names { spec, system };
    let krate = &spec.krate;
    let Some(name) = spec.name.as_ref() else {
        return TokenStream::new();
    };
    let attrs = &spec.attrs;
    let vis = &spec.vis;
    let n = system.order;
    let dim = 2 * n + 1;
    let n_lit = Literal::usize_unsuffixed(n);
    let dim_lit = Literal::usize_unsuffixed(dim);
    let lu_call = padded_lu_call(krate, &dim_lit);
    let unknown = spec
        .unknown
        .as_ref()
        .map(|i| i.to_string())
        .unwrap_or_default();
    let (fields, zero_fields) = struct_fields(spec, system);
    let hoist = hoist_items(&names, system);
    let (hoisted_fields, hoisted_zero, hoist_calls, hoist_fns) =
        (hoist.fields, hoist.zero, hoist.calls, hoist.fns);
    let (block_fns, block_calls) =
        block_items(&names, krate, &system.matrix, "block", &quote!(matrix));
    let rhs = rhs_fn(
        &names,
        &system.rhs,
        &format_ident!("assemble_rhs"),
        " Right-hand side: the known terms, harmonics 0..N.",
    );
    let (prepared_ty, prepared_impl) = prepared_items(&names, spec, system, name);
    let text = formulas(spec, system);
    let struct_doc = format!(
        " Harmonic balance of order N = {n} for the unknown `{unknown}(τ)`, generated by \
         `hbm_system!`: `K_h Δ = rhs` with `Δ = {}` ({dim} unknowns). \
         See [`Self::FORMULAS`] for the balanced formulas.",
        basis_text(n)
    );
    quote! {
        #(#attrs)*
        #[doc = #struct_doc]
        #[derive(Clone, Copy, Debug, PartialEq)]
        #[allow(non_snake_case)]
        #vis struct #name {
            #(#fields,)*
        }

        #prepared_ty

        #[allow(non_snake_case, unused_variables, clippy::all)]
        const _: () = {
            /// Hoisted series: products, lets, coefficient series, right-hand side.
            #[derive(Clone, Copy)]
            struct Hoisted {
                #(#hoisted_fields,)*
            }

            impl ::core::default::Default for #name {
                fn default() -> Self {
                    Self::ZERO
                }
            }

            impl #name {
                /// Harmonic order N.
                pub const ORDER: usize = #n_lit;
                /// Dimension `2N+1` of `K_h`.
                pub const DIM: usize = #dim_lit;
                /// The balanced formulas as text (hoisted series, `K_h` entries, right-hand side).
                pub const FORMULAS: &'static str = #text;
                /// All inputs and constants zero.
                pub const ZERO: Self = Self { #(#zero_fields,)* };

                /// Fill `matrix` with `K_h` (rows: mean, then `cos`/`sin` coefficients of each
                /// harmonic, no extra normalisation) and `rhs` with the balanced right-hand side.
                pub fn assemble(&self, matrix: &mut [[f64; #dim_lit]; #dim_lit], rhs: &mut [f64; #dim_lit]) {
                    let h = self.hoist();
                    *matrix = [[0.0; #dim_lit]; #dim_lit];
                    #(#block_calls)*
                    *rhs = self.assemble_rhs(&h);
                }

                /// Solve `K_h Δ = rhs` with a fixed-size LU factorisation (partial pivoting),
                /// allocating nothing; a singular `K_h` is an error.
                pub fn solve(&self) -> ::core::result::Result<[f64; #dim_lit], #krate::private::SingularMatrix> {
                    let mut matrix = [[0.0; #dim_lit]; #dim_lit];
                    let mut rhs = [0.0; #dim_lit];
                    self.assemble(&mut matrix, &mut rhs);
                    #lu_call
                    ::core::result::Result::Ok(rhs)
                }

                fn hoist(&self) -> Hoisted {
                    let mut h = Hoisted { #(#hoisted_zero,)* };
                    #(#hoist_calls)*
                    h
                }

                #(#hoist_fns)*

                #(#block_fns)*

                #rhs
            }

            #prepared_impl
        };
    }
}
