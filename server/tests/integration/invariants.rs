//! Property test: random sequences of structure editing and management
//! operations, applied by an in-process server, never break the store's
//! invariants, checked after every operation through the inquiry functions
//! alone: every `execute_structure` names a structure that exists (no
//! dangling reference), the element pointer lies between 0 and the open
//! structure's length, the structure network has no cycle, and every
//! posted structure exists.

use std::collections::{BTreeMap, BTreeSet};

use phigs_client::protocol::{EditMode, Operation, Points3, ReferenceFlag, Reply, WorkstationType};
use phigs_client::{Client, ClientOptions};
use phigs_server::render::BackendChoice;
use phigs_server::{Server, ServerConfig};
use proptest::prelude::*;

/// Structure identifiers the operations pick from: few, so that they meet.
const IDS: std::ops::RangeInclusive<i32> = 1..=5;
const WORKSTATION: i32 = 1;

fn operation() -> impl Strategy<Value = Operation> {
    let id = || IDS;
    let small = || -2..8i32;
    prop_oneof![
        3 => id().prop_map(|id| Operation::OpenStructure { id }),
        2 => Just(Operation::CloseStructure),
        3 => id().prop_map(|id| Operation::ExecuteStructure { id }),
        2 => (1..=3i32).prop_map(|label| Operation::Label { label }),
        2 => Just(Operation::Polyline3 {
            points: Points3::from(vec![[0.0, 0.0, 0.0], [1.0, 1.0, 0.0]]),
        }),
        2 => small().prop_map(|position| Operation::SetElementPointer { position }),
        1 => small().prop_map(|offset| Operation::OffsetElementPointer { offset }),
        1 => (1..=3i32).prop_map(|label| Operation::SetElementPointerAtLabel { label }),
        2 => Just(Operation::DeleteElement),
        1 => (small(), small()).prop_map(|(first, last)| Operation::DeleteElementRange { first, last }),
        1 => (1..=3i32, 1..=3i32)
            .prop_map(|(first, second)| Operation::DeleteElementsBetweenLabels { first, second }),
        1 => id().prop_map(|id| Operation::EmptyStructure { id }),
        2 => id().prop_map(|id| Operation::DeleteStructure { id }),
        1 => (id(), prop_oneof![Just(ReferenceFlag::Delete), Just(ReferenceFlag::Keep)])
            .prop_map(|(id, references)| Operation::DeleteStructureNetwork { id, references }),
        1 => Just(Operation::DeleteAllStructures),
        1 => (id(), id()).prop_map(|(original, result)| Operation::ChangeStructureIdentifier { original, result }),
        1 => (id(), id()).prop_map(|(original, result)| Operation::ChangeStructureReferences { original, result }),
        1 => (id(), id()).prop_map(|(original, result)| {
            Operation::ChangeStructureIdentifierAndReferences { original, result }
        }),
        1 => id().prop_map(|id| Operation::CopyAllElementsFromStructure { id }),
        1 => prop_oneof![Just(EditMode::Insert), Just(EditMode::Replace)]
            .prop_map(|mode| Operation::SetEditMode { mode }),
        2 => id().prop_map(|structure| Operation::PostStructure {
            workstation: WORKSTATION,
            structure,
            priority: 0.5,
        }),
        1 => id().prop_map(|structure| Operation::UnpostStructure {
            workstation: WORKSTATION,
            structure,
        }),
    ]
}

async fn request(client: &mut Client, op: Operation) -> Reply {
    client.request(op).await.expect("an inquiry is answered")
}

/// Each structure's `execute_structure` targets, read back element by
/// element through `inquire_element_content`.
async fn network(client: &mut Client) -> Result<BTreeMap<i32, (usize, Vec<i32>)>, String> {
    let Reply::StructureIdentifiers { ids } =
        request(client, Operation::InquireStructureIdentifiers).await
    else {
        return Err("no structure identifiers".into());
    };
    let mut network = BTreeMap::new();
    for structure in ids {
        let mut children = Vec::new();
        let mut len = 0;
        loop {
            let op = Operation::InquireElementContent {
                structure,
                element: len as i32 + 1,
            };
            match client.request(op).await {
                Ok(Reply::ElementContent {
                    element: Some(element),
                }) => {
                    if let Operation::ExecuteStructure { id } = element {
                        children.push(id);
                    }
                    len += 1;
                }
                _ => break,
            }
        }
        network.insert(structure, (len, children));
    }
    Ok(network)
}

fn has_cycle(network: &BTreeMap<i32, (usize, Vec<i32>)>) -> Option<i32> {
    // Depth-first, colouring structures on the current path.
    fn visit(
        id: i32,
        network: &BTreeMap<i32, (usize, Vec<i32>)>,
        on_path: &mut BTreeSet<i32>,
        done: &mut BTreeSet<i32>,
    ) -> Option<i32> {
        if on_path.contains(&id) {
            return Some(id);
        }
        if !done.insert(id) {
            return None;
        }
        on_path.insert(id);
        for &child in network.get(&id).map(|(_, c)| c.as_slice()).unwrap_or(&[]) {
            if let Some(found) = visit(child, network, on_path, done) {
                return Some(found);
            }
        }
        on_path.remove(&id);
        None
    }
    let mut done = BTreeSet::new();
    network
        .keys()
        .find_map(|&id| visit(id, network, &mut BTreeSet::new(), &mut done))
}

async fn check_invariants(client: &mut Client) -> Result<(), String> {
    let network = network(client).await?;
    for (id, (_, children)) in &network {
        if let Some(missing) = children.iter().find(|c| !network.contains_key(c)) {
            return Err(format!(
                "structure {id} executes missing structure {missing}"
            ));
        }
    }
    if let Some(id) = has_cycle(&network) {
        return Err(format!("the network has a cycle through structure {id}"));
    }
    if let Reply::OpenStructure { id: Some(open) } =
        request(client, Operation::InquireOpenStructure).await
    {
        let pointer = client
            .inquire_element_pointer()
            .await
            .map_err(|e| e.to_string())?;
        let len = network.get(&open).map_or(0, |(len, _)| *len);
        if pointer as usize > len {
            return Err(format!(
                "element pointer {pointer} is past the {len} elements of open structure {open}"
            ));
        }
        if !network.contains_key(&open) {
            return Err(format!("open structure {open} does not exist"));
        }
    }
    let posted = client
        .inquire_posted_structures(WORKSTATION)
        .await
        .map_err(|e| e.to_string())?;
    if let Some(gone) = posted.iter().find(|p| !network.contains_key(&p.structure)) {
        return Err(format!(
            "posted structure {} does not exist",
            gone.structure
        ));
    }
    Ok(())
}

async fn run_sequence(server: &Server, ops: Vec<Operation>) -> Result<(), String> {
    let stream = server.connect_in_process();
    let mut client = Client::over_stream(stream, ClientOptions::default())
        .await
        .map_err(|e| e.to_string())?;
    client
        .send(Operation::OpenWorkstation {
            id: WORKSTATION,
            kind: WorkstationType::Offscreen {
                width: 8,
                height: 8,
            },
        })
        .await
        .map_err(|e| e.to_string())?;
    for (step, op) in ops.into_iter().enumerate() {
        let name = op.name();
        client.send(op).await.map_err(|e| e.to_string())?;
        // Refusals are expected; only what they leave behind matters.
        client.sync().await.map_err(|e| e.to_string())?;
        check_invariants(&mut client)
            .await
            .map_err(|e| format!("after step {step} ({name}): {e}"))?;
    }
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 256, ..ProptestConfig::default() })]

    #[test]
    fn random_edits_keep_the_store_consistent(ops in proptest::collection::vec(operation(), 1..40)) {
        let runtime = tokio::runtime::Builder::new_current_thread().enable_all().build().unwrap();
        let outcome = runtime.block_on(async {
            let server = Server::start(ServerConfig {
                backend: BackendChoice::Cpu,
                ..ServerConfig::default()
            })
            .map_err(|e| e.to_string())?;
            run_sequence(&server, ops).await
        });
        prop_assert!(outcome.is_ok(), "{}", outcome.unwrap_err());
    }
}
