//! Unit tests of the pipeline: snapshots of the generated code of a tiny system.

use quote::quote;

fn pretty(tokens: proc_macro2::TokenStream) -> String {
    match syn::parse2::<syn::File>(tokens.clone()) {
        Ok(file) => prettyplease::unparse(&file),
        Err(e) => format!("unparsable output ({e}):\n{tokens}"),
    }
}

#[test]
fn tiny_system_code() {
    let out = crate::expand(quote! {
        [crate]
        /// A tiny periodic system.
        pub struct Tiny;
        N = 1;
        unknown x;
        input q[N];
        constant m, c;
        equation m * d2(x) + c * d(x) + q * x = 1.0;
    });
    insta::assert_snapshot!("tiny_system_code", pretty(out));
}

/// With a `parameter`: the coefficient series split by its power, and the prepared form.
#[test]
fn tiny_prepared_code() {
    let out = crate::expand(quote! {
        [crate]
        /// A tiny periodic system in a parameter `t`.
        pub struct TinyP;
        N = 1;
        unknown x;
        input q[N], f[N];
        constant m, c;
        parameter t;
        equation m / (t * t) * d2(x) + c / t * d(x) + q * x = 1.0 + f / t;
    });
    insta::assert_snapshot!("tiny_prepared_code", pretty(out));
}

#[test]
fn parameter_in_a_let_is_refused() {
    let out = crate::expand(quote! {
        [crate]
        pub struct Bad;
        N = 1;
        unknown x;
        input q[N];
        constant m;
        parameter t;
        let K = t * q;
        equation m * d2(x) + K * x = 1.0;
    });
    let s = out.to_string();
    assert!(s.contains("cannot appear in a `let`"), "{s}");
}

#[test]
fn errors_are_combined() {
    let out = crate::expand(quote! {
        [crate]
        pub struct Bad;
        N = 1;
        unknown x;
        input q[N];
        equation foo * x + x * d(x) + d(q) * x = bar;
    });
    let s = out.to_string();
    assert!(s.contains("unknown symbol `foo`"), "{s}");
    assert!(s.contains("unknown symbol `bar`"), "{s}");
    assert!(s.contains("nonlinear"), "{s}");
    assert!(s.contains("coefficient `q`"), "{s}");
}

#[test]
fn product_rules() {
    use crate::model::{Atom, Poly, SeriesRef, series_mul};
    // (cos θ)(cos θ) = ½ + ½ cos 2θ ; (sin θ)(sin θ) = ½ − ½ cos 2θ ; sin θ cos θ = ½ sin 2θ
    let a = |i| Poly::atom(Atom::Coef(SeriesRef::Input(0), i));
    let b = |i| Poly::atom(Atom::Coef(SeriesRef::Input(1), i));
    let x = vec![Poly::zero(), a(1), a(2)];
    let y = vec![Poly::zero(), b(1), b(2)];
    let p = series_mul(&x, &y, 2);
    let ab = |i, j| a(i).mul(&b(j));
    let mut mean = ab(1, 1);
    mean.add_scaled(&ab(2, 2), 1.0);
    let mut expect0 = Poly::zero();
    expect0.add_scaled(&mean, 0.5);
    assert_eq!(p[0], expect0);
    let mut c2 = Poly::zero();
    c2.add_scaled(&ab(1, 1), 0.5);
    c2.add_scaled(&ab(2, 2), -0.5);
    assert_eq!(p[3], c2);
    let mut s2 = Poly::zero();
    s2.add_scaled(&ab(1, 2), 0.5);
    s2.add_scaled(&ab(2, 1), 0.5);
    assert_eq!(p[4], s2);
    assert!(p[1].is_zero() && p[2].is_zero());
}
