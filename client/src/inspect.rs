//! `phigs inspect`: what a running server holds, gathered with the PHIGS
//! inquiries: its sessions, structures (with their element counts),
//! workstations (type, posted structures and nodes) and the data hierarchy
//! of nodes; and one structure's elements as `pinq_elem_type_size` and
//! `pinq_elem_content` give them.

use std::collections::BTreeMap;
use std::fmt::{self, Write as _};

use phigs_protocol::{
    ElementKind, ErrorCode, NodeKindSpec, Operation, PhigsError, PostedNode, PostedStructure,
    Reply, SessionInfo, WorkstationType,
};

use crate::client::Client;
use crate::error::ClientError;

/// Inquiries sent in one go before their replies are read.
const PIPELINE: usize = 256;

/// The node every hierarchy starts from.
const WORLD: i32 = 0;

/// What `phigs inspect` shows of a server.
#[derive(Clone, Debug, PartialEq)]
pub struct Overview {
    /// The open sessions, or why the server did not list them.
    pub sessions: Result<Vec<SessionInfo>, PhigsError>,
    /// Every structure, by identifier ascending.
    pub structures: Vec<StructureSummary>,
    /// Every open workstation, by identifier ascending.
    pub workstations: Vec<WorkstationSummary>,
    /// The data hierarchy depth first from WORLD, children in creation
    /// order.
    pub nodes: Vec<NodeLine>,
}

/// One structure of the store.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct StructureSummary {
    /// Its identifier.
    pub id: i32,
    /// Its number of elements.
    pub elements: u32,
}

/// One open workstation.
#[derive(Clone, Debug, PartialEq)]
pub struct WorkstationSummary {
    /// Its identifier.
    pub id: i32,
    /// Its type, when the server says (from `inquire_server_state`).
    pub kind: Option<WorkstationType>,
    /// The structures posted to it, lowest priority first.
    pub posted: Vec<PostedStructure>,
    /// The node branches posted to it.
    pub posted_nodes: Vec<PostedNode>,
}

/// One node of the hierarchy.
#[derive(Clone, Debug, PartialEq)]
pub struct NodeLine {
    /// How far below WORLD (WORLD: 0).
    pub depth: usize,
    /// Its identifier.
    pub id: i32,
    /// Its name (empty: anonymous).
    pub name: String,
    /// Its type and datum.
    pub kind: NodeKindSpec,
    /// A JOINT's current DOF.
    pub dof: Option<f64>,
}

/// One element of a structure, as the element inquiries give it.
#[derive(Clone, Debug, PartialEq)]
pub struct ElementLine {
    /// Its position, from 1.
    pub number: u32,
    /// Its type.
    pub kind: ElementKind,
    /// Bytes of its data record.
    pub size: u32,
    /// The operation that recreates it.
    pub content: Option<Operation>,
}

/// Gathers the [`Overview`] of the server `client` is connected to.
pub async fn overview(client: &mut Client) -> Result<Overview, ClientError> {
    let sessions = match client.request(Operation::InquireSessions).await {
        Ok(Reply::Sessions { sessions }) => Ok(sessions),
        Ok(_) => return Err(ClientError::UnexpectedReply("inquire_sessions")),
        Err(ClientError::Phigs(error)) => Err(error),
        Err(error) => return Err(error),
    };
    let Reply::StructureIdentifiers { ids } = client
        .request(Operation::InquireStructureIdentifiers)
        .await?
    else {
        return Err(ClientError::UnexpectedReply(
            "inquire_structure_identifiers",
        ));
    };
    let mut structures = Vec::with_capacity(ids.len());
    for id in ids {
        let elements = element_count(client, id).await?;
        structures.push(StructureSummary { id, elements });
    }
    Ok(Overview {
        sessions,
        structures,
        workstations: workstations(client).await?,
        nodes: nodes(client).await?,
    })
}

/// The elements of structure `id`, from the first to the last (error 201
/// when there is no such structure).
pub async fn structure_elements(
    client: &mut Client,
    id: i32,
) -> Result<Vec<ElementLine>, ClientError> {
    let count = element_count(client, id).await?;
    let mut lines = Vec::with_capacity(count as usize);
    let mut first = 1;
    while first <= count {
        let last = count.min(first + PIPELINE as u32 - 1);
        let mut asked = Vec::with_capacity(PIPELINE);
        for number in first..=last {
            let element = i32::try_from(number).unwrap_or(i32::MAX);
            let structure = id;
            let kind = Operation::InquireElementTypeAndSize { structure, element };
            let content = Operation::InquireElementContent { structure, element };
            asked.push((
                number,
                client.send(kind).await?,
                client.send(content).await?,
            ));
        }
        for (number, kind, content) in asked {
            let Reply::ElementTypeAndSize { kind, size } = client.wait_for(kind).await?? else {
                return Err(ClientError::UnexpectedReply(
                    "inquire_element_type_and_size",
                ));
            };
            let Reply::ElementContent { element } = client.wait_for(content).await?? else {
                return Err(ClientError::UnexpectedReply("inquire_element_content"));
            };
            lines.push(ElementLine {
                number,
                kind,
                size,
                content: element,
            });
        }
        first = last + 1;
    }
    Ok(lines)
}

/// The number of elements of structure `id`: the last position
/// `inquire_element_type_and_size` answers, found by doubling then halving.
async fn element_count(client: &mut Client, id: i32) -> Result<u32, ClientError> {
    // `present` is a position known to exist, `absent` one known not to.
    let (mut present, mut absent) = (0_u32, 1_u32);
    while element_exists(client, id, absent).await? {
        present = absent;
        absent = match absent.checked_mul(2) {
            Some(next) if next <= i32::MAX as u32 => next,
            _ => return Ok(i32::MAX as u32),
        };
    }
    while absent - present > 1 {
        let middle = present + (absent - present) / 2;
        if element_exists(client, id, middle).await? {
            present = middle;
        } else {
            absent = middle;
        }
    }
    Ok(present)
}

/// Whether structure `id` has an element at `position` (0 always exists).
async fn element_exists(client: &mut Client, id: i32, position: u32) -> Result<bool, ClientError> {
    let element = i32::try_from(position).unwrap_or(i32::MAX);
    let op = Operation::InquireElementTypeAndSize {
        structure: id,
        element,
    };
    match client.request(op).await {
        Ok(_) => Ok(true),
        Err(ClientError::Phigs(error)) if error.code == ErrorCode::BAD_ELEMENT => Ok(false),
        Err(error) => Err(error),
    }
}

async fn workstations(client: &mut Client) -> Result<Vec<WorkstationSummary>, ClientError> {
    let Reply::WorkstationIdentifiers { ids } = client
        .request(Operation::InquireSetOfOpenWorkstations)
        .await?
    else {
        return Err(ClientError::UnexpectedReply(
            "inquire_set_of_open_workstations",
        ));
    };
    if ids.is_empty() {
        return Ok(Vec::new());
    }
    // Only the server's state says how each workstation was opened.
    let kinds: BTreeMap<i32, WorkstationType> =
        match client.request(Operation::InquireServerState).await {
            Ok(Reply::ServerState { operations }) => operations
                .into_iter()
                .filter_map(|op| match op {
                    Operation::OpenWorkstation { id, kind } => Some((id, kind)),
                    _ => None,
                })
                .collect(),
            Ok(_) | Err(ClientError::Phigs(_)) => BTreeMap::new(),
            Err(error) => return Err(error),
        };
    let mut summaries = Vec::with_capacity(ids.len());
    for id in ids {
        let posted = client.inquire_posted_structures(id).await?;
        let posted_nodes = match client
            .request(Operation::InquirePostedNodes { workstation: id })
            .await?
        {
            Reply::PostedNodes { nodes } => nodes,
            _ => return Err(ClientError::UnexpectedReply("inquire_posted_nodes")),
        };
        summaries.push(WorkstationSummary {
            id,
            kind: kinds.get(&id).cloned(),
            posted,
            posted_nodes,
        });
    }
    Ok(summaries)
}

/// What `inquire_node` says of one node.
struct NodeReply {
    name: String,
    children: Vec<i32>,
    kind: NodeKindSpec,
    dof: Option<f64>,
}

/// The hierarchy, asked for one generation at a time (each generation's
/// inquiries in one go), then laid out depth first.
async fn nodes(client: &mut Client) -> Result<Vec<NodeLine>, ClientError> {
    let mut known: BTreeMap<i32, NodeReply> = BTreeMap::new();
    let mut generation = vec![WORLD];
    while !generation.is_empty() {
        let mut next = Vec::new();
        for chunk in generation.chunks(PIPELINE) {
            let mut asked = Vec::with_capacity(chunk.len());
            for &id in chunk {
                asked.push((id, client.send(Operation::InquireNode { id }).await?));
            }
            for (id, seq) in asked {
                let Reply::Node {
                    name,
                    children,
                    kind,
                    dof,
                    ..
                } = client.wait_for(seq).await??
                else {
                    return Err(ClientError::UnexpectedReply("inquire_node"));
                };
                next.extend(children.iter().filter(|c| !known.contains_key(c)));
                known.insert(
                    id,
                    NodeReply {
                        name,
                        children,
                        kind,
                        dof,
                    },
                );
            }
        }
        generation = next;
    }
    let mut lines = Vec::with_capacity(known.len());
    let mut stack = vec![(WORLD, 0)];
    while let Some((id, depth)) = stack.pop() {
        let Some(node) = known.remove(&id) else {
            continue;
        };
        stack.extend(node.children.iter().rev().map(|&child| (child, depth + 1)));
        lines.push(NodeLine {
            depth,
            id,
            name: node.name,
            kind: node.kind,
            dof: node.dof,
        });
    }
    Ok(lines)
}

impl fmt::Display for Overview {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match &self.sessions {
            Ok(sessions) => {
                writeln!(f, "sessions: {}", sessions.len())?;
                writeln!(
                    f,
                    "  {:>8}  {:<20}  {:>9}  {:>12}  {:>10}  topics",
                    "session", "client", "open", "applied", "pending"
                )?;
                for s in sessions {
                    let open = s.open_structure.map_or("-".to_owned(), |id| id.to_string());
                    let topics: Vec<String> = s.topics.iter().map(topic_label).collect();
                    writeln!(
                        f,
                        "  {:>8}  {:<20}  {open:>9}  {:>12}  {:>10}  {}",
                        s.session,
                        s.client_name,
                        s.operations_applied,
                        s.pending_bytes,
                        if topics.is_empty() {
                            "-".to_owned()
                        } else {
                            topics.join(",")
                        }
                    )?;
                }
            }
            Err(error) => writeln!(f, "sessions: not listed by the server ({error})")?,
        }
        writeln!(f, "structures: {}", self.structures.len())?;
        if !self.structures.is_empty() {
            writeln!(f, "  {:>11}  {:>10}", "structure", "elements")?;
        }
        for s in &self.structures {
            writeln!(f, "  {:>11}  {:>10}", s.id, s.elements)?;
        }
        writeln!(f, "workstations: {}", self.workstations.len())?;
        if !self.workstations.is_empty() {
            writeln!(f, "  {:>11}  {:<24}  posted", "workstation", "type")?;
        }
        for w in &self.workstations {
            let kind = w.kind.as_ref().map_or("-".to_owned(), workstation_label);
            let mut posted: Vec<String> = w
                .posted
                .iter()
                .map(|p| format!("structure {} ({})", p.structure, p.priority))
                .collect();
            posted.extend(
                w.posted_nodes
                    .iter()
                    .map(|p| format!("node {} ({})", p.node, p.priority)),
            );
            let posted = if posted.is_empty() {
                "-".to_owned()
            } else {
                posted.join(", ")
            };
            writeln!(f, "  {:>11}  {kind:<24}  {posted}", w.id)?;
        }
        writeln!(f, "nodes: {}", self.nodes.len())?;
        for node in &self.nodes {
            let mut line = format!(
                "  {}{} {}",
                "  ".repeat(node.depth),
                node.id,
                node_label(&node.kind)
            );
            if !node.name.is_empty() {
                let _ = write!(line, " {:?}", node.name);
            }
            if let Some(dof) = node.dof {
                let _ = write!(line, " dof {dof}");
            }
            writeln!(f, "{line}")?;
        }
        Ok(())
    }
}

/// A structure's elements as a table: number, type, size, content (the
/// element as its operation in script form).
pub fn element_table(id: i32, lines: &[ElementLine]) -> String {
    let mut out = format!("structure {id}: {} elements\n", lines.len());
    if lines.is_empty() {
        return out;
    }
    let kinds: Vec<String> = lines.iter().map(|l| enum_label(&l.kind)).collect();
    let width = kinds.iter().map(String::len).max().unwrap_or(0).max(4);
    let _ = writeln!(
        out,
        "{:>8}  {:<width$}  {:>8}  content",
        "element", "type", "size"
    );
    for (line, kind) in lines.iter().zip(&kinds) {
        let content = line
            .content
            .as_ref()
            .and_then(|op| serde_json::to_string(op).ok())
            .unwrap_or_else(|| "-".to_owned());
        let _ = writeln!(
            out,
            "{:>8}  {kind:<width$}  {:>8}  {content}",
            line.number, line.size
        );
    }
    out
}

/// A data-free enum value by its script name (`polyline3`, `structures`).
fn enum_label<T: serde::Serialize + fmt::Debug>(value: &T) -> String {
    match serde_json::to_value(value) {
        Ok(serde_json::Value::String(name)) => name,
        Ok(other) => other.to_string(),
        Err(_) => format!("{value:?}"),
    }
}

fn topic_label(topic: &phigs_protocol::Topic) -> String {
    match topic {
        phigs_protocol::Topic::Structure(id) => format!("structure {id}"),
        other => enum_label(other),
    }
}

fn workstation_label(kind: &WorkstationType) -> String {
    match kind {
        WorkstationType::Offscreen { width, height } => format!("offscreen {width}x{height}"),
        WorkstationType::Window { width, height, .. } => format!("window {width}x{height}"),
    }
}

fn node_label(kind: &NodeKindSpec) -> String {
    match kind {
        NodeKindSpec::Neutral => "neutral".to_owned(),
        NodeKindSpec::Joint { translational, .. } => {
            let motion = if *translational {
                "translational"
            } else {
                "rotational"
            };
            format!("joint {motion}")
        }
        NodeKindSpec::Free { scalable: true } => "free scalable".to_owned(),
        NodeKindSpec::Free { scalable: false } => "free".to_owned(),
        NodeKindSpec::Figure { structure } => format!("figure (structure {structure})"),
        NodeKindSpec::Camera => "camera".to_owned(),
        NodeKindSpec::Light { light_index } => format!("light {light_index}"),
        NodeKindSpec::Terminal { type_id, data } => {
            format!("terminal type {type_id} ({} bytes)", data.len())
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use phigs_protocol::Points3;

    #[test]
    fn element_table_lists_number_type_size_and_content() {
        let lines = [
            ElementLine {
                number: 1,
                kind: ElementKind::SetPolylineColourIndex,
                size: 8,
                content: Some(Operation::SetPolylineColourIndex { index: 2 }),
            },
            ElementLine {
                number: 2,
                kind: ElementKind::Polyline3,
                size: 36,
                content: Some(Operation::Polyline3 {
                    points: Points3(vec![[0.0, 0.0, 0.0], [1.0, 1.0, 0.0]]),
                }),
            },
        ];
        let table = element_table(7, &lines);
        let rows: Vec<&str> = table.lines().collect();
        assert_eq!(rows[0], "structure 7: 2 elements");
        let first: Vec<&str> = rows[2].split_whitespace().collect();
        assert_eq!(first[..3], ["1", "set_polyline_colour_index", "8"]);
        assert!(rows[2].contains(r#""index":2"#), "{}", rows[2]);
        let second: Vec<&str> = rows[3].split_whitespace().collect();
        assert_eq!(second[..3], ["2", "polyline3", "36"]);
    }
}
