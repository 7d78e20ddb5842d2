//! [`Writer`]: what the report's sections write into (the markdown so far, the figures
//! and the claims tested), shared by every section.

use super::cases::Plan;
use super::claims::Claim;
use super::results::Results;
use crate::error::CliError;
use crate::plot::Chart;
use crate::study::figures::FigureSet;
use crate::study::markdown::Markdown;
use crate::study::runner::CaseResult;

/// What the sections write into.
pub struct Writer<'a> {
    /// The study's size.
    pub plan: &'a Plan,
    /// Every run.
    pub res: &'a Results,
    /// The report so far.
    pub md: Markdown,
    /// The figures so far.
    pub figs: FigureSet,
    /// The claims tested so far.
    pub claims: Vec<Claim>,
}

impl Writer<'_> {
    /// Draws a figure, embeds it with `caption` and names the runs it shows.
    pub fn figure(
        &mut self,
        name: &str,
        title: &str,
        charts: &[Chart],
        columns: usize,
        caption: &str,
        runs: &[&CaseResult],
    ) -> Result<(), CliError> {
        let file = self.figs.draw(name, title, charts, columns)?;
        let mut names: Vec<&str> = runs.iter().map(|r| r.case.name.as_str()).collect();
        names.dedup();
        let runs = names
            .iter()
            .map(|n| format!("`{n}`"))
            .collect::<Vec<_>>()
            .join(", ");
        self.md.figure(
            &file,
            name,
            &format!("{caption} Runs (scenarios/NAME.toml): {runs}."),
        );
        Ok(())
    }
}
