//! The audit log (admins): who did what and when, newest first, a page at a time.

use super::layout::esc;
use crate::console::db::AuditRow;

/// Entries per page.
pub const PER_PAGE: u32 = 50;

/// Page `page` (from 1) of `pages`, holding `rows`.
pub fn audit(rows: &[AuditRow], page: u64, pages: u64, total: u64) -> String {
    let mut b = format!(
        r#"<p>{total} recorded action(s), newest first; page <b id="page">{page}</b> of {pages}.</p><table id="audit"><tr><th>When</th><th>Who</th><th>What</th><th>Detail</th></tr>"#
    );
    for r in rows {
        b.push_str(&format!(
            r#"<tr><td class="date" data-t="{t}">{t}</td><td>{who}</td><td class="action">{what}</td><td>{detail}</td></tr>"#,
            t = r.at,
            who = esc(r.user.as_deref().unwrap_or("(nobody logged in)")),
            what = esc(&r.action),
            detail = esc(&r.detail),
        ));
    }
    b.push_str("</table><p>");
    if page > 1 {
        b.push_str(&format!(
            r#"<a href="/audit?page={}" id="newer">◀ newer</a> "#,
            page - 1
        ));
    }
    if page < pages {
        b.push_str(&format!(
            r#"<a href="/audit?page={}" id="older">older ▶</a>"#,
            page + 1
        ));
    }
    b.push_str("</p><script>document.querySelectorAll('.date').forEach(e=>e.textContent=new Date(e.dataset.t*1000).toLocaleString())</script>");
    b
}
