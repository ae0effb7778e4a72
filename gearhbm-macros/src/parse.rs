//! Parse: the DSL's statements into declarations and expression syntax trees.
//!
//! ```text
//! [crate path]                      // passed by gearhbm_core::hbm_system!
//! #[attrs] pub struct Name;         // the generated type
//! N = 4;                            // harmonic order, 1 ≤ N ≤ MAX_ORDER
//! unknown x;                        // the unknown x(τ)
//! input k[N], p[2*N], e[3];         // periodic inputs and their harmonics
//! constant m, c;                    // scalar constants (f64)
//! parameter t;                      // optional: the one constant that varies per solve
//! let K = k * (1.0 + c * p);        // a named periodic coefficient (kept whole)
//! equation m * d2(x) + K * x = e;   // linear in x, d(x), d2(x), …
//! text expanded;                    // optional: formula text with products substituted
//! ```

use proc_macro2::{Span, TokenStream};
use syn::parse::{Parse, ParseStream};
use syn::{Attribute, Expr, Ident, LitInt, Token, Visibility};

/// Number of harmonics of an input: `N`, `k*N` or a fixed integer.
#[derive(Clone, Copy, Debug)]
pub enum Harmonics {
    /// `k * N`
    TimesN(usize),
    /// a literal count
    Fixed(usize),
}

/// One `input name[harmonics]` declaration.
pub struct InputDecl {
    pub name: Ident,
    pub harmonics: Harmonics,
}

/// One `let name = expr;` periodic definition.
pub struct LetDecl {
    pub name: Ident,
    pub expr: Expr,
}

/// The parsed invocation.
pub struct Spec {
    /// Path of the runtime crate (tokens of `$crate`).
    pub krate: TokenStream,
    pub attrs: Vec<Attribute>,
    pub vis: Visibility,
    pub name: Option<Ident>,
    pub order: Option<LitInt>,
    pub unknown: Option<Ident>,
    pub inputs: Vec<InputDecl>,
    pub constants: Vec<Ident>,
    /// Index into `constants` of the `parameter` (a constant that varies per solve).
    pub parameter: Option<usize>,
    pub lets: Vec<LetDecl>,
    /// `(lhs, rhs, span of the whole equation)`
    pub equation: Option<(Expr, Expr, Span)>,
    pub expanded_text: bool,
}

const STATEMENTS: &str = "expected one of `pub struct Name;`, `N = 4;`, `unknown x;`, \
     `input k[N], p[2*N];`, `constant m, c;`, `parameter t;`, `let K = …;`, `equation … = …;`, `text expanded;`";

impl Parse for Spec {
    fn parse(input: ParseStream) -> syn::Result<Self> {
        if !input.peek(syn::token::Bracket) {
            return Err(input
                .error("hbm_system_impl! is internal: invoke `gearhbm_core::hbm_system! { … }`"));
        }
        let content;
        syn::bracketed!(content in input);
        let krate: TokenStream = content.parse()?;
        let mut spec = Spec {
            krate,
            attrs: Vec::new(),
            vis: Visibility::Inherited,
            name: None,
            order: None,
            unknown: None,
            inputs: Vec::new(),
            constants: Vec::new(),
            parameter: None,
            lets: Vec::new(),
            equation: None,
            expanded_text: false,
        };
        while !input.is_empty() {
            if input.peek(Token![#]) || input.peek(Token![pub]) || input.peek(Token![struct]) {
                let attrs = input.call(Attribute::parse_outer)?;
                let vis: Visibility = input.parse()?;
                let _: Token![struct] = input.parse()?;
                let name: Ident = input.parse()?;
                let _: Token![;] = input.parse()?;
                if spec.name.is_some() {
                    return Err(syn::Error::new(
                        name.span(),
                        "the type is named twice: keep one `struct Name;`",
                    ));
                }
                spec.attrs = attrs;
                spec.vis = vis;
                spec.name = Some(name);
                continue;
            }
            if input.peek(Token![let]) {
                let _: Token![let] = input.parse()?;
                let name: Ident = input.parse()?;
                let _: Token![=] = input.parse()?;
                let expr: Expr = input.parse()?;
                let _: Token![;] = input.parse()?;
                spec.lets.push(LetDecl { name, expr });
                continue;
            }
            let kw: Ident = input
                .parse()
                .map_err(|e| syn::Error::new(e.span(), STATEMENTS))?;
            match kw.to_string().as_str() {
                "N" => {
                    let _: Token![=] = input.parse()?;
                    let lit: LitInt = input.parse().map_err(|e| {
                        syn::Error::new(
                            e.span(),
                            "the order must be an integer literal, e.g. `N = 4;`",
                        )
                    })?;
                    let _: Token![;] = input.parse()?;
                    spec.order = Some(lit);
                }
                "unknown" => {
                    let name: Ident = input.parse()?;
                    let _: Token![;] = input.parse()?;
                    if spec.unknown.is_some() {
                        return Err(syn::Error::new(
                            name.span(),
                            "only one unknown is supported: keep one `unknown x;`",
                        ));
                    }
                    spec.unknown = Some(name);
                }
                "input" => loop {
                    let name: Ident = input.parse()?;
                    let content;
                    syn::bracketed!(content in input);
                    let h: Expr = content.parse()?;
                    let harmonics = parse_harmonics(&h)?;
                    spec.inputs.push(InputDecl { name, harmonics });
                    if input.peek(Token![;]) {
                        let _: Token![;] = input.parse()?;
                        break;
                    }
                    let _: Token![,] = input.parse()?;
                },
                "constant" => loop {
                    let name: Ident = input.parse()?;
                    spec.constants.push(name);
                    if input.peek(Token![;]) {
                        let _: Token![;] = input.parse()?;
                        break;
                    }
                    let _: Token![,] = input.parse()?;
                },
                "parameter" => {
                    let name: Ident = input.parse()?;
                    let _: Token![;] = input.parse()?;
                    if spec.parameter.is_some() {
                        return Err(syn::Error::new(
                            name.span(),
                            "only one parameter is supported: keep one `parameter t;`",
                        ));
                    }
                    spec.parameter = Some(spec.constants.len());
                    spec.constants.push(name);
                }
                "equation" => {
                    let expr: Expr = input.parse()?;
                    let _: Token![;] = input.parse()?;
                    let span = syn::spanned::Spanned::span(&expr);
                    let Expr::Assign(assign) = expr else {
                        return Err(syn::Error::new(
                            span,
                            "write the equation as `lhs = rhs;`, e.g. `equation d2(x) + k * x = f;`",
                        ));
                    };
                    if spec.equation.is_some() {
                        return Err(syn::Error::new(
                            kw.span(),
                            "only one `equation` is supported",
                        ));
                    }
                    spec.equation = Some((*assign.left, *assign.right, span));
                }
                "text" => {
                    let what: Ident = input.parse()?;
                    let _: Token![;] = input.parse()?;
                    if what != "expanded" {
                        return Err(syn::Error::new(
                            what.span(),
                            "unknown text option: write `text expanded;`",
                        ));
                    }
                    spec.expanded_text = true;
                }
                _ => return Err(syn::Error::new(kw.span(), STATEMENTS)),
            }
        }
        Ok(spec)
    }
}

fn parse_harmonics(expr: &Expr) -> syn::Result<Harmonics> {
    let bad = || {
        syn::Error::new_spanned(
            expr,
            "the harmonics of an input must be `N`, `k*N` (e.g. `2*N`) or an integer literal",
        )
    };
    let is_n = |e: &Expr| matches!(e, Expr::Path(p) if p.path.is_ident("N"));
    let int = |e: &Expr| match e {
        Expr::Lit(syn::ExprLit {
            lit: syn::Lit::Int(i),
            ..
        }) => i.base10_parse::<usize>().ok(),
        _ => None,
    };
    if is_n(expr) {
        return Ok(Harmonics::TimesN(1));
    }
    if let Some(n) = int(expr) {
        return Ok(Harmonics::Fixed(n));
    }
    if let Expr::Binary(b) = expr
        && matches!(b.op, syn::BinOp::Mul(_))
    {
        if let (Some(k), true) = (int(&b.left), is_n(&b.right)) {
            return Ok(Harmonics::TimesN(k));
        }
        if let (true, Some(k)) = (is_n(&b.left), int(&b.right)) {
            return Ok(Harmonics::TimesN(k));
        }
    }
    Err(bad())
}
