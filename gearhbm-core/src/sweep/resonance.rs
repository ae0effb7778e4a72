//! Resonances of the parametrically excited pair from the poles of the harmonic pencil.
