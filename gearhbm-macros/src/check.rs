//! Check: every semantic rule of the DSL, with a spanned message that says what to write
//! instead. All errors are collected and combined (`syn::Error::combine`).

use std::collections::HashMap;

use proc_macro2::Span;
use syn::spanned::Spanned;
use syn::{BinOp, Expr, Lit, UnOp};

use crate::parse::{Harmonics, Spec};

/// Largest order the macro unrolls: `K_h` is `(2N+1)×(2N+1)` and the formulas grow as
/// `N²`; beyond this use the run-time Galerkin assembly.
pub const MAX_ORDER: usize = 16;

/// What a name in an expression denotes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Sym {
    Unknown,
    /// input index
    Input(usize),
    /// constant index
    Const(usize),
    /// let index
    Let(usize),
}

/// The result of checking: resolved order, harmonics and symbol table.
pub struct Checked {
    pub order: usize,
    /// harmonics of each input, in declaration order
    pub input_harmonics: Vec<usize>,
    pub symbols: HashMap<String, Sym>,
}

/// Facts about a checked sub-expression.
#[derive(Clone, Copy)]
struct Info {
    /// degree in the unknown and its derivatives
    degree: u32,
    /// depends on τ through an input or let
    periodic: bool,
    /// a product/quotient of numbers and constants (no sum), usable as a divisor
    monomial: bool,
}

struct Checker {
    symbols: HashMap<String, Sym>,
    unknown: String,
    errors: Option<syn::Error>,
}

impl Checker {
    fn error(&mut self, span: Span, msg: impl std::fmt::Display) {
        let e = syn::Error::new(span, msg);
        match &mut self.errors {
            Some(all) => all.combine(e),
            None => self.errors = Some(e),
        }
    }

    fn error_at(&mut self, tokens: &dyn quote::ToTokens, msg: impl std::fmt::Display) {
        let e = syn::Error::new_spanned(tokens, msg);
        match &mut self.errors {
            Some(all) => all.combine(e),
            None => self.errors = Some(e),
        }
    }

    fn expr(&mut self, expr: &Expr) -> Info {
        let ok = Info {
            degree: 0,
            periodic: false,
            monomial: true,
        };
        match expr {
            Expr::Lit(l) => match &l.lit {
                Lit::Int(_) | Lit::Float(_) => ok,
                _ => {
                    self.error(
                        l.span(),
                        "only numeric literals are allowed, e.g. `2.0` or `0.5`",
                    );
                    ok
                }
            },
            Expr::Path(p) => {
                let Some(ident) = p.path.get_ident() else {
                    self.error(p.span(), "use a declared symbol name, not a path");
                    return ok;
                };
                match self.symbols.get(&ident.to_string()) {
                    Some(Sym::Unknown) => Info {
                        degree: 1,
                        periodic: false,
                        monomial: false,
                    },
                    Some(Sym::Input(_)) | Some(Sym::Let(_)) => Info {
                        degree: 0,
                        periodic: true,
                        monomial: false,
                    },
                    Some(Sym::Const(_)) => ok,
                    None => {
                        let unknown = self.unknown.clone();
                        self.error(
                            ident.span(),
                            format!(
                                "unknown symbol `{ident}`: declare it with `constant {ident};` or \
                                 `input {ident}[N];` (or define it with `let {ident} = …;` before use); \
                                 the unknown is `{unknown}`"
                            ),
                        );
                        ok
                    }
                }
            }
            Expr::Paren(p) => self.expr(&p.expr),
            Expr::Group(g) => self.expr(&g.expr),
            Expr::Unary(u) => match u.op {
                UnOp::Neg(_) => self.expr(&u.expr),
                _ => {
                    self.error(u.span(), "unsupported operator: only unary `-` is allowed");
                    ok
                }
            },
            Expr::Binary(b) => {
                let l = self.expr(&b.left);
                let r = self.expr(&b.right);
                match b.op {
                    BinOp::Add(_) | BinOp::Sub(_) => Info {
                        degree: l.degree.max(r.degree),
                        periodic: l.periodic || r.periodic,
                        monomial: false,
                    },
                    BinOp::Mul(_) => {
                        if l.degree + r.degree > 1 {
                            let unknown = self.unknown.clone();
                            self.error_at(
                                b,
                                format!(
                                    "this product is nonlinear in the unknown `{unknown}`: hbm_system! \
                                     balances linear equations only; write each term with `{unknown}`, \
                                     `d({unknown})` or `d2({unknown})` at most once, times known coefficients"
                                ),
                            );
                        }
                        Info {
                            degree: l.degree + r.degree,
                            periodic: l.periodic || r.periodic,
                            monomial: l.monomial && r.monomial,
                        }
                    }
                    BinOp::Div(_) => {
                        if r.degree > 0 || r.periodic {
                            self.error_at(
                                &b.right,
                                "can only divide by numbers and constants: this divisor depends on τ; \
                                 declare its reciprocal as an input (e.g. `input inv_k[N];`) and multiply",
                            );
                        } else if !r.monomial {
                            self.error_at(
                                &b.right,
                                "can only divide by a product of numbers and constants: declare a \
                                 constant holding this sum (e.g. `constant s;`) and divide by it",
                            );
                        }
                        Info {
                            monomial: l.monomial && r.monomial,
                            ..l
                        }
                    }
                    _ => {
                        self.error_at(b, "unsupported operator: use `+`, `-`, `*` and `/`");
                        ok
                    }
                }
            }
            Expr::Call(c) => {
                let func = match &*c.func {
                    Expr::Path(p) => p.path.get_ident().map(|i| i.to_string()),
                    _ => None,
                };
                let unknown = self.unknown.clone();
                match func.as_deref() {
                    Some("d") | Some("d2") => {
                        if c.args.len() != 1 {
                            self.error(
                                c.span(),
                                format!("a derivative takes one argument: `d({unknown})`"),
                            );
                            return ok;
                        }
                        let arg = &c.args[0];
                        let mut inner = arg;
                        while let Expr::Paren(p) = inner {
                            inner = &p.expr;
                        }
                        match inner {
                            Expr::Path(p) if p.path.is_ident(&unknown) => Info {
                                degree: 1,
                                periodic: false,
                                monomial: false,
                            },
                            Expr::Call(_) => self.expr(inner),
                            other => {
                                let name = quote::ToTokens::to_token_stream(other).to_string();
                                let sym = self.symbols.get(&name).copied();
                                let msg = match sym {
                                    Some(Sym::Input(_)) | Some(Sym::Let(_))
                                    | Some(Sym::Const(_)) => format!(
                                        "a derivative can only be applied to the unknown `{unknown}`, not to \
                                         the coefficient `{name}`: supply its derivative as its own input \
                                         (e.g. `input d_{name}[N];`)"
                                    ),
                                    _ => format!(
                                        "a derivative can only be applied to the unknown itself: write \
                                         `d({unknown})` or `d2({unknown})` and multiply by coefficients outside"
                                    ),
                                };
                                self.error_at(other, msg);
                                ok
                            }
                        }
                    }
                    _ => {
                        self.error(
                            c.func.span(),
                            format!("unknown function: only the derivatives `d({unknown})` and `d2({unknown})` exist"),
                        );
                        ok
                    }
                }
            }
            other => {
                self.error_at(
                    other,
                    "unsupported expression: write the equation with numbers, declared symbols, \
                     `+ - * /`, parentheses, `d(x)` and `d2(x)`",
                );
                ok
            }
        }
    }
}

/// Check the parsed invocation; on success resolve the order and the symbols.
/// Whether `expr` uses the identifier `name`.
fn mentions(expr: &syn::Expr, name: &str) -> bool {
    fn walk(t: proc_macro2::TokenStream, name: &str) -> bool {
        t.into_iter().any(|tt| match tt {
            proc_macro2::TokenTree::Ident(i) => i == name,
            proc_macro2::TokenTree::Group(g) => walk(g.stream(), name),
            _ => false,
        })
    }
    walk(quote::ToTokens::to_token_stream(expr), name)
}

pub fn check(spec: &Spec) -> syn::Result<Checked> {
    let mut errors: Option<syn::Error> = None;
    let mut push = |e: syn::Error| match &mut errors {
        Some(all) => all.combine(e),
        None => errors = Some(e),
    };
    let call = Span::call_site();
    if spec.name.is_none() {
        push(syn::Error::new(
            call,
            "missing the generated type's name: add `pub struct Name;`",
        ));
    }
    let mut order = 1;
    match &spec.order {
        None => push(syn::Error::new(
            call,
            "missing the order: add e.g. `N = 4;`",
        )),
        Some(lit) => match lit.base10_parse::<usize>() {
            Ok(0) => push(syn::Error::new(
                lit.span(),
                "N = 0 has no harmonics to balance: write `N = 1;` or more",
            )),
            Ok(n) if n > MAX_ORDER => push(syn::Error::new(
                lit.span(),
                format!(
                    "N = {n} is beyond the size budget of hbm_system! (N ≤ {MAX_ORDER}: a \
                     {d}×{d} matrix unrolled); write `N = {MAX_ORDER};` or less, or use the run-time \
                     Galerkin assembly (gearhbm_core::hbm) for large orders",
                    d = 2 * MAX_ORDER + 1
                ),
            )),
            Ok(n) => order = n,
            Err(e) => push(e),
        },
    }
    let unknown = match &spec.unknown {
        Some(u) => u.to_string(),
        None => {
            push(syn::Error::new(
                call,
                "missing the unknown: add e.g. `unknown x;`",
            ));
            "x".to_string()
        }
    };
    let mut symbols = HashMap::new();
    let mut declare = |name: &syn::Ident, sym: Sym, push: &mut dyn FnMut(syn::Error)| {
        let s = name.to_string();
        if matches!(s.as_str(), "d" | "d2" | "N") {
            push(syn::Error::new(
                name.span(),
                format!("`{s}` is reserved: choose another name"),
            ));
        } else if symbols.insert(s.clone(), sym).is_some() {
            push(syn::Error::new(
                name.span(),
                format!("`{s}` is declared twice: rename one"),
            ));
        }
    };
    if let Some(u) = &spec.unknown {
        declare(u, Sym::Unknown, &mut push);
    }
    let mut input_harmonics = Vec::new();
    for (i, inp) in spec.inputs.iter().enumerate() {
        declare(&inp.name, Sym::Input(i), &mut push);
        let h = match inp.harmonics {
            Harmonics::TimesN(k) => k * order,
            Harmonics::Fixed(h) => h,
        };
        if h > 4 * MAX_ORDER {
            push(syn::Error::new(
                inp.name.span(),
                format!(
                    "input `{}` has {h} harmonics, beyond the size budget (at most {})",
                    inp.name,
                    4 * MAX_ORDER
                ),
            ));
        }
        input_harmonics.push(h);
    }
    for (i, c) in spec.constants.iter().enumerate() {
        declare(c, Sym::Const(i), &mut push);
    }
    let mut checker = Checker {
        symbols,
        unknown: unknown.clone(),
        errors: None,
    };
    let parameter = spec.parameter.map(|i| spec.constants[i].to_string());
    for (j, l) in spec.lets.iter().enumerate() {
        if let Some(p) = &parameter
            && mentions(&l.expr, p)
        {
            checker.error(
                l.expr.span(),
                format!(
                    "the parameter `{p}` cannot appear in a `let` (a let is hoisted out of the \
                     per-solve work whole): write the terms with `{p}` in the equation"
                ),
            );
        }
        let info = checker.expr(&l.expr);
        if info.degree > 0 {
            checker.error(
                l.expr.span(),
                format!(
                    "a `let` defines a known periodic coefficient and cannot contain the unknown \
                     `{unknown}`: move that term into the equation"
                ),
            );
        }
        let s = l.name.to_string();
        if checker.symbols.contains_key(&s) || matches!(s.as_str(), "d" | "d2" | "N") {
            checker.error(
                l.name.span(),
                format!("`{s}` is already declared: choose another name"),
            );
        }
        checker.symbols.insert(s.clone(), Sym::Let(j));
    }
    if let Some((lhs, rhs, span)) = &spec.equation {
        let l = checker.expr(lhs);
        let r = checker.expr(rhs);
        if l.degree == 0 && r.degree == 0 {
            checker.error(
                *span,
                format!("the equation does not contain the unknown `{unknown}`"),
            );
        }
    } else {
        checker.error(
            call,
            format!("missing the equation: add e.g. `equation d2({unknown}) + k * {unknown} = f;`"),
        );
    }
    if let Some(e) = checker.errors {
        push(e);
    }
    match errors {
        Some(e) => Err(e),
        None => Ok(Checked {
            order,
            input_harmonics,
            symbols: checker.symbols,
        }),
    }
}
