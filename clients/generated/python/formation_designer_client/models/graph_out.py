from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from ..models.graph_out_kind import GraphOutKind
from typing import cast

if TYPE_CHECKING:
  from ..models.communication_edge import CommunicationEdge
  from ..models.edge_out import EdgeOut





T = TypeVar("T", bound="GraphOut")



@_attrs_define
class GraphOut:
    """ The communication graph read off the closed loop (docs/theory.md §1, §4).

        Attributes:
            communication_edges (list[CommunicationEdge]): The gain's pattern F[i, j] ≠ 0: what each agent must receive
                (differs from edges when A is not diagonal).
            edges (list[EdgeOut]): Edges j → i for every M[i, j] ≠ 0, i ≠ j.
            has_spanning_tree (bool): Some agent reaches every agent.
            kind (GraphOutKind): Exact shape when it is a named one.
            n (int): Number of agents.
            rooted_count (int): Number of roots.
            roots (list[int]): Agents from which every agent is reachable.
            source_components (list[list[int]]): Strongly connected components no edge enters (two singletons: 2-rooted).
            tolerance (float): Relative zero tolerance used.
     """

    communication_edges: list[CommunicationEdge]
    edges: list[EdgeOut]
    has_spanning_tree: bool
    kind: GraphOutKind
    n: int
    rooted_count: int
    roots: list[int]
    source_components: list[list[int]]
    tolerance: float





    def to_dict(self) -> dict[str, Any]:
        from ..models.communication_edge import CommunicationEdge # noqa: PLC0415
        from ..models.edge_out import EdgeOut # noqa: PLC0415
        communication_edges = []
        for communication_edges_item_data in self.communication_edges:
            communication_edges_item = communication_edges_item_data.to_dict()
            communication_edges.append(communication_edges_item)



        edges = []
        for edges_item_data in self.edges:
            edges_item = edges_item_data.to_dict()
            edges.append(edges_item)



        has_spanning_tree = self.has_spanning_tree

        kind = self.kind.value

        n = self.n

        rooted_count = self.rooted_count

        roots = self.roots



        source_components = []
        for source_components_item_data in self.source_components:
            source_components_item = source_components_item_data


            source_components.append(source_components_item)



        tolerance = self.tolerance


        field_dict: dict[str, Any] = {}

        field_dict.update({
            "communication_edges": communication_edges,
            "edges": edges,
            "has_spanning_tree": has_spanning_tree,
            "kind": kind,
            "n": n,
            "rooted_count": rooted_count,
            "roots": roots,
            "source_components": source_components,
            "tolerance": tolerance,
        })

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.communication_edge import CommunicationEdge # noqa: PLC0415
        from ..models.edge_out import EdgeOut # noqa: PLC0415
        d = dict(src_dict)
        communication_edges = []
        _communication_edges = d.pop("communication_edges")
        for communication_edges_item_data in (_communication_edges):
            communication_edges_item = CommunicationEdge.from_dict(communication_edges_item_data)



            communication_edges.append(communication_edges_item)


        edges = []
        _edges = d.pop("edges")
        for edges_item_data in (_edges):
            edges_item = EdgeOut.from_dict(edges_item_data)



            edges.append(edges_item)


        has_spanning_tree = d.pop("has_spanning_tree")

        kind = GraphOutKind(d.pop("kind"))




        n = d.pop("n")

        rooted_count = d.pop("rooted_count")

        roots = cast(list[int], d.pop("roots"))


        source_components = []
        _source_components = d.pop("source_components")
        for source_components_item_data in (_source_components):
            source_components_item = cast(list[int], source_components_item_data)

            source_components.append(source_components_item)


        tolerance = d.pop("tolerance")

        graph_out = cls(
            communication_edges=communication_edges,
            edges=edges,
            has_spanning_tree=has_spanning_tree,
            kind=kind,
            n=n,
            rooted_count=rooted_count,
            roots=roots,
            source_components=source_components,
            tolerance=tolerance,
        )

        return graph_out

