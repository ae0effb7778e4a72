//! [`Case`]: one gear pair case, parsed and checked, and kept as its self-contained TOML
//! table so that it can be changed key by key, written back and sent elsewhere.

use std::path::{Path, PathBuf};
use std::sync::Arc;

use gearhbm_core::bearings::Bearings;
use gearhbm_core::contact::ContactModel;
use gearhbm_core::hbm::SolverOptions;
use gearhbm_core::mesh_stiffness::{MeshStiffness, StaticMesh};
use gearhbm_core::model::{GearInput, GearModel};
use gearhbm_core::stiffness::StiffnessInput;

use crate::build::build;
use crate::error::{CaseError, Result};
use crate::file::CaseFile;
use crate::key_position::key_position;
use crate::keys;
use crate::numbers::array;
use crate::solver_section::{SolverOverrides, SolverSection};

/// A parsed and checked case: the model, the bearings, the solver options, the contact
/// law, and the TOML table they came from (with CSV tables inlined, so the table alone
/// reproduces the case).
#[derive(Clone, Debug)]
pub struct Case {
    origin: String,
    base: PathBuf,
    // shared: a copy with other solver keys (every command-line override) must not copy
    // a measured table of 10⁵ nodes, nor the model built from it
    table: Arc<toml::Table>,
    input: Arc<GearInput>,
    model: Arc<GearModel>,
    speed_rpm: Option<f64>,
    bearings: Option<Bearings>,
    solver: SolverSection,
    options: SolverOptions,
    contact: ContactModel,
    mesh_geometry: Option<(MeshStiffness, StaticMesh)>,
}

/// The key an error names, as a case-file key: a table name (`mesh.stiffness`) or a key
/// in one (`mesh.stiffness.kk`).
fn source_key(e: &gearhbm_core::error::Error) -> Option<&str> {
    match e {
        gearhbm_core::error::Error::Invalid { key, .. } => Some(key.as_str()),
        _ => None,
    }
}

impl Case {
    /// Reads, parses and checks a case file; CSV tables named by `file = "…"` are read
    /// relative to its directory.
    pub fn load(path: impl AsRef<Path>) -> Result<Case> {
        let path = path.as_ref();
        let bytes = std::fs::read(path).map_err(|source| CaseError::Read {
            path: path.to_path_buf(),
            source,
        })?;
        let origin = path.display().to_string();
        let text = crate::text::utf8(&bytes, &origin)?;
        let base = path.parent().unwrap_or(Path::new("."));
        Self::parse(text, &origin, base)
    }

    /// Parses case-file text. `origin` names it in errors (a path, or e.g. `"case"`);
    /// `base` is the directory relative to which `file = "…"` tables are read.
    pub fn parse(text: &str, origin: &str, base: &Path) -> Result<Case> {
        let syntax = |e: toml::de::Error| CaseError::Syntax {
            origin: origin.to_string(),
            message: missing_table(&e).unwrap_or_else(|| e.to_string().trim_end().to_string()),
        };
        // typed from the text, for messages with the line and column of the bad key
        let file: CaseFile = toml::from_str(text).map_err(syntax)?;
        let table: toml::Table = toml::from_str(text).map_err(syntax)?;
        Self::from_parts(file, table, origin, base).map_err(|e| match e {
            CaseError::Model {
                origin,
                source: source @ gearhbm_core::error::Error::Invalid { .. },
            } => match source_key(&source).and_then(|k| key_position(text, k)) {
                Some((line, column)) => CaseError::InFile {
                    origin,
                    line,
                    column,
                    source,
                },
                None => CaseError::Model { origin, source },
            },
            other => other,
        })
    }

    /// A case from a TOML table (the structure of the case file).
    pub fn from_table(table: toml::Table, origin: &str, base: &Path) -> Result<Case> {
        let file: CaseFile =
            toml::Value::Table(table.clone())
                .try_into()
                .map_err(|e: toml::de::Error| CaseError::Syntax {
                    origin: origin.to_string(),
                    message: e.to_string().trim_end().to_string(),
                })?;
        Self::from_parts(file, table, origin, base)
    }

    /// A case from its table and the same table deserialised.
    fn from_parts(
        file: CaseFile,
        mut table: toml::Table,
        origin: &str,
        base: &Path,
    ) -> Result<Case> {
        let model_err = |source| CaseError::Model {
            origin: origin.to_string(),
            source,
        };
        let (input, bearings, mesh_geometry) = build(&file, base).map_err(model_err)?;
        let model = GearModel::new(&input).map_err(model_err)?;
        if let Some(s) = file.load.speed_rpm {
            model.check_speed("load.speed_rpm", s).map_err(model_err)?;
        }
        let options = file.solver.options().map_err(model_err)?;
        let contact = match &file.contact {
            None => ContactModel::Linear,
            Some(c) => c.model().map_err(model_err)?,
        };
        if mesh_geometry.is_none() {
            inline_tables(&mut table, &input.stiffness);
        }
        Ok(Case {
            origin: origin.to_string(),
            base: base.to_path_buf(),
            table: Arc::new(table),
            input: Arc::new(input),
            model: Arc::new(model),
            speed_rpm: file.load.speed_rpm,
            bearings,
            solver: file.solver,
            options,
            contact,
            mesh_geometry,
        })
    }

    /// A case built in code from the model input, optional bearings (which need the
    /// masses) and an optional default speed; solver defaults, linear contact. Change
    /// those with [`Case::with_solver`] and [`Case::with`].
    pub fn from_input(
        input: &GearInput,
        bearings: Option<&Bearings>,
        speed_rpm: Option<f64>,
    ) -> Result<Case> {
        Self::from_table(table_of(input, bearings, speed_rpm), "case", Path::new("."))
    }

    /// The case as TOML text (self-contained: tables inline), which [`Case::parse`]
    /// reads back into the same case.
    pub fn to_toml(&self) -> String {
        toml::to_string(&*self.table).unwrap_or_default()
    }

    /// The case's TOML table.
    pub fn table(&self) -> &toml::Table {
        &self.table
    }

    /// Where the case came from (its path, or `"case"`), as errors name it.
    pub fn origin(&self) -> &str {
        &self.origin
    }

    /// A copy with one key changed: `key` is a dotted case-file name
    /// (`mesh.friction_coefficient`), or its last component where that is unambiguous
    /// (`friction_coefficient`); see [`crate::NUMERIC_KEYS`]. The copy is checked like a
    /// case file.
    pub fn with(&self, key: &str, value: impl Into<toml::Value>) -> Result<Case> {
        self.with_all([(key, value.into())])
    }

    /// A copy with several keys changed at once (checked together, so that values that
    /// only make sense together can be given).
    pub fn with_all<'k>(
        &self,
        changes: impl IntoIterator<Item = (&'k str, toml::Value)>,
    ) -> Result<Case> {
        let mut t = (*self.table).clone();
        for (k, v) in changes {
            keys::set(&mut t, k, v).map_err(|source| CaseError::Model {
                origin: self.origin.clone(),
                source,
            })?;
        }
        Self::from_table(t, &self.origin, &self.base)
    }

    /// A copy with `[solver]` keys overridden (what the command line's `--order`,
    /// `--method`, … do).
    pub fn with_solver(&self, overrides: &SolverOverrides) -> Result<Case> {
        if overrides.is_empty() {
            return Ok(self.clone());
        }
        let section = overrides.apply(&self.solver);
        let options = section.options().map_err(|source| CaseError::Model {
            origin: self.origin.clone(),
            source,
        })?;
        let mut c = self.clone();
        Arc::make_mut(&mut c.table).insert("solver".into(), toml::Value::Table(section.to_table()));
        c.solver = section;
        c.options = options;
        Ok(c)
    }

    /// The same case with the linear contact model (its `[contact]` section removed):
    /// what the teeth would do if they never separated.
    pub fn linear(&self) -> Result<Case> {
        let mut t = (*self.table).clone();
        t.remove("contact");
        Self::from_table(t, &self.origin, &self.base)
    }

    /// A copy at pinion torque `torque` (N m): with the gear geometry the stiffness is
    /// recomputed for it; a given `[load] torque_gear` is scaled in proportion.
    pub fn at_torque(&self, torque: f64) -> Result<Case> {
        let mut changes = vec![("load.torque_pinion", toml::Value::Float(torque))];
        if let Some(tg) = self.input.torque_gear
            && self.input.torque_pinion > 0.0
        {
            changes.push((
                "load.torque_gear",
                toml::Value::Float(tg * torque / self.input.torque_pinion),
            ));
        }
        self.with_all(changes)
    }

    /// The model input.
    pub fn input(&self) -> &GearInput {
        &self.input
    }

    /// The model.
    pub fn model(&self) -> &GearModel {
        &self.model
    }

    /// `[load] speed_rpm`, if given.
    pub fn speed_rpm(&self) -> Option<f64> {
        self.speed_rpm
    }

    /// `[bearings]`, if given.
    pub fn bearings(&self) -> Option<&Bearings> {
        self.bearings.as_ref()
    }

    /// `[solver]` as written (with overrides applied).
    pub fn solver_section(&self) -> &SolverSection {
        &self.solver
    }

    /// The resolved solver options.
    pub fn options(&self) -> &SolverOptions {
        &self.options
    }

    /// `[contact]`: the contact law (linear when the section is absent).
    pub fn contact(&self) -> &ContactModel {
        &self.contact
    }

    /// With `[mesh.stiffness] kind = "geometry"`: the compliance model and the static
    /// mesh at `[load] torque_pinion`.
    pub fn mesh_geometry(&self) -> Option<&(MeshStiffness, StaticMesh)> {
        self.mesh_geometry.as_ref()
    }
}

/// Replaces `file = "…"` in `[mesh.stiffness]` by the arrays read from it, so the table
/// is self-contained.
fn inline_tables(table: &mut toml::Table, stiffness: &StiffnessInput) {
    let Some(toml::Value::Table(mesh)) = table.get_mut("mesh") else {
        return;
    };
    let Some(toml::Value::Table(st)) = mesh.get_mut("stiffness") else {
        return;
    };
    if st.remove("file").is_none() {
        return;
    }
    match stiffness {
        StiffnessInput::Profile { rho, k } => {
            st.insert("rho".into(), array(rho));
            st.insert("k".into(), array(k));
        }
        StiffnessInput::Table { tau, k } => {
            st.insert("tau".into(), array(tau));
            for (i, col) in k.iter().enumerate() {
                st.insert(format!("k{i}"), array(col));
            }
        }
        StiffnessInput::Rectangular { .. } => {}
    }
}

/// The case-file table of a model input built in code.
fn table_of(input: &GearInput, bearings: Option<&Bearings>, speed_rpm: Option<f64>) -> toml::Table {
    use toml::Value::{Float, Integer, String as Text, Table};
    let mut pair = toml::Table::new();
    let p = &input.pair;
    pair.insert("pinion_teeth".into(), Integer(p.pinion_teeth.into()));
    pair.insert("gear_teeth".into(), Integer(p.gear_teeth.into()));
    for (k, v) in [
        ("base_radius_pinion", p.base_radius_pinion),
        ("base_radius_gear", p.base_radius_gear),
        ("outside_radius_pinion", p.outside_radius_pinion),
        ("outside_radius_gear", p.outside_radius_gear),
        ("center_distance", p.center_distance),
        ("pressure_angle_deg", p.pressure_angle.to_degrees()),
        ("inertia_pinion", input.inertia_pinion),
        ("inertia_gear", input.inertia_gear),
    ] {
        pair.insert(k.into(), Float(v));
    }
    let mut load = toml::Table::new();
    load.insert("torque_pinion".into(), Float(input.torque_pinion));
    if let Some(t) = input.torque_gear {
        load.insert("torque_gear".into(), Float(t));
    }
    if let Some(s) = speed_rpm {
        load.insert("speed_rpm".into(), Float(s));
    }
    let mut stiffness = toml::Table::new();
    match &input.stiffness {
        StiffnessInput::Profile { rho, k } => {
            stiffness.insert("kind".into(), Text("profile".into()));
            stiffness.insert("rho".into(), array(rho));
            stiffness.insert("k".into(), array(k));
        }
        StiffnessInput::Table { tau, k } => {
            stiffness.insert("kind".into(), Text("table".into()));
            stiffness.insert("tau".into(), array(tau));
            for (i, col) in k.iter().enumerate() {
                stiffness.insert(format!("k{i}"), array(col));
            }
        }
        StiffnessInput::Rectangular { k } => {
            stiffness.insert("kind".into(), Text("rectangular".into()));
            stiffness.insert("k".into(), Float(*k));
        }
    }
    let mut mesh = toml::Table::new();
    mesh.insert(
        "friction_coefficient".into(),
        Float(input.friction_coefficient),
    );
    mesh.insert("damping_ratio".into(), Float(input.damping_ratio));
    mesh.insert("stiffness".into(), Table(stiffness));
    if let Some((tau, e)) = &input.static_error {
        let mut se = toml::Table::new();
        se.insert("tau".into(), array(tau));
        se.insert("e".into(), array(e));
        mesh.insert("static_error".into(), Table(se));
    }
    let mut t = toml::Table::new();
    if let Some(b) = bearings {
        pair.insert("mass_pinion".into(), Float(b.mass_pinion));
        pair.insert("mass_gear".into(), Float(b.mass_gear));
        let mut bt = toml::Table::new();
        for (k, v) in [
            ("stiffness_x", b.stiffness_x_pinion),
            ("stiffness_y", b.stiffness_y_pinion),
            ("damping_ratio", b.damping_ratio_pinion),
            ("stiffness_x_gear", b.stiffness_x_gear),
            ("stiffness_y_gear", b.stiffness_y_gear),
            ("damping_ratio_gear", b.damping_ratio_gear),
        ] {
            bt.insert(k.into(), Float(v));
        }
        t.insert("bearings".into(), Table(bt));
    }
    t.insert("pair".into(), Table(pair));
    t.insert("load".into(), Table(load));
    t.insert("mesh".into(), Table(mesh));
    t
}

/// The message for a case file without one of its required tables: the parser reports
/// the missing field at line 1, column 1 (the document), whatever line 1 holds, often a
/// comment.
fn missing_table(e: &toml::de::Error) -> Option<String> {
    let name = e
        .message()
        .strip_prefix("missing field `")?
        .strip_suffix('`')?;
    // a key missing from a table that starts the file is reported at 0 too
    let required = ["pair", "load", "mesh"].contains(&name);
    let at_document = e.span().is_none_or(|s| s.start == 0);
    (required && at_document).then(|| {
        format!("the [{name}] table is missing (every case file has [pair], [load] and [mesh])")
    })
}
