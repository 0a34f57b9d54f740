//! A heightfield that a BRDF borrows or shares: the Rust API borrows (no
//! copy, no reference count), an owner without a lifetime — a Python
//! object, a cache — shares an `Arc`.

use std::ops::Deref;
use std::sync::Arc;

use super::Heightfield;

/// A borrowed or shared [`Heightfield`]; it dereferences to the heightfield
/// either way, and `From` makes either from `&Heightfield` or
/// `Arc<Heightfield>`, so that `WaveBrdf::new(&hf, …)` and
/// `WaveBrdf::new(Arc::clone(&hf), …)` both work.
#[derive(Clone, Debug)]
pub enum HeightfieldRef<'a> {
    Borrowed(&'a Heightfield),
    Shared(Arc<Heightfield>),
}

impl Deref for HeightfieldRef<'_> {
    type Target = Heightfield;
    fn deref(&self) -> &Heightfield {
        match self {
            HeightfieldRef::Borrowed(hf) => hf,
            HeightfieldRef::Shared(hf) => hf,
        }
    }
}

impl<'a> From<&'a Heightfield> for HeightfieldRef<'a> {
    fn from(hf: &'a Heightfield) -> Self {
        HeightfieldRef::Borrowed(hf)
    }
}

impl From<Arc<Heightfield>> for HeightfieldRef<'_> {
    fn from(hf: Arc<Heightfield>) -> Self {
        HeightfieldRef::Shared(hf)
    }
}

impl From<Heightfield> for HeightfieldRef<'_> {
    fn from(hf: Heightfield) -> Self {
        HeightfieldRef::Shared(Arc::new(hf))
    }
}
