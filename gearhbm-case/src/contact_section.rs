//! `[contact]`: the contact law of the mesh (docs/contact.md).

use gearhbm_core::contact::{Backlash, ContactDamping, ContactModel};
use gearhbm_core::error::Error;
use serde::Deserialize;

use crate::numbers::opt_number;

/// `[contact]` as written.
#[derive(Clone, Debug, Default, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub(crate) struct ContactSection {
    pub model: Option<String>,
    #[serde(default, deserialize_with = "opt_number")]
    pub backlash: Option<f64>,
    pub damping: Option<String>,
}

impl ContactSection {
    /// The contact model; every key given is checked, used or not.
    pub fn model(&self) -> Result<ContactModel, Error> {
        let damping = match self.damping.as_deref() {
            None | Some("contact") => ContactDamping::Contact,
            Some("always") => ContactDamping::Always,
            Some(other) => {
                return Err(Error::invalid(
                    "contact.damping",
                    format!("unknown damping \"{other}\"; use contact or always"),
                ));
            }
        };
        let backlash = self
            .backlash
            .map(|b| Backlash::new(b, damping))
            .transpose()?;
        match (self.model.as_deref(), backlash) {
            (None | Some("linear"), None) => {
                if self.damping.is_some() {
                    return Err(Error::invalid(
                        "contact.damping",
                        "applies to model = \"backlash\" only",
                    ));
                }
                Ok(ContactModel::Linear)
            }
            (None | Some("linear"), Some(_)) => Err(Error::invalid(
                "contact.backlash",
                "applies to model = \"backlash\" only; set contact.model = \"backlash\"",
            )),
            (Some("backlash"), Some(b)) => Ok(ContactModel::Backlash(b)),
            (Some("backlash"), None) => Err(Error::invalid(
                "contact.backlash",
                "missing: the total backlash along the line of action in m (inf for the drive flank only)",
            )),
            (Some(other), _) => Err(Error::invalid(
                "contact.model",
                format!("unknown model \"{other}\"; use linear or backlash"),
            )),
        }
    }
}
