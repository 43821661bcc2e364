from http import HTTPStatus
from typing import Any, cast
from urllib.parse import quote

import httpx

from ...client import AuthenticatedClient, Client
from ...types import Response, UNSET
from ... import errors

from ...models.http_validation_error import HTTPValidationError
from ...models.problem import Problem
from ...models.repair_request import RepairRequest
from ...models.repair_response import RepairResponse
from ...types import UNSET, Unset
from typing import cast



def _get_kwargs(
    *,
    body: RepairRequest,
    keep: bool | Unset = False,

) -> dict[str, Any]:
    headers: dict[str, Any] = {}


    

    params: dict[str, Any] = {}

    params["keep"] = keep


    params = {k: v for k, v in params.items() if v is not UNSET and v is not None}


    _kwargs: dict[str, Any] = {
        "method": "post",
        "url": "/v1/repair",
        "params": params,
    }

    _kwargs["json"] = body.to_dict()

    headers["Content-Type"] = "application/json"

    _kwargs["headers"] = headers
    return _kwargs



def _parse_response(*, client: AuthenticatedClient | Client, response: httpx.Response) -> HTTPValidationError | Problem | Problem | RepairResponse | None:
    if response.status_code == 200:
        response_200 = RepairResponse.from_dict(response.json())



        return response_200

    if response.status_code == 401:
        response_401 = Problem.from_dict(response.json())



        return response_401

    if response.status_code == 403:
        response_403 = Problem.from_dict(response.json())



        return response_403

    if response.status_code == 404:
        response_404 = Problem.from_dict(response.json())



        return response_404

    if response.status_code == 413:
        response_413 = Problem.from_dict(response.json())



        return response_413

    if response.status_code == 415:
        response_415 = Problem.from_dict(response.json())



        return response_415

    if response.status_code == 422:
        def _parse_response_422(data: object) -> HTTPValidationError | Problem:
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                componentsschemas_unprocessable_entity_type_0 = HTTPValidationError.from_dict(data)



                return componentsschemas_unprocessable_entity_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            if not isinstance(data, dict):
                raise TypeError()
            componentsschemas_unprocessable_entity_type_1 = Problem.from_dict(data)



            return componentsschemas_unprocessable_entity_type_1

        response_422 = _parse_response_422(response.json())

        return response_422

    if client.raise_on_unexpected_status:
        raise errors.UnexpectedStatus(response.status_code, response.content)
    else:
        return None


def _build_response(*, client: AuthenticatedClient | Client, response: httpx.Response) -> Response[HTTPValidationError | Problem | Problem | RepairResponse]:
    return Response(
        status_code=HTTPStatus(response.status_code),
        content=response.content,
        headers=response.headers,
        parsed=_parse_response(client=client, response=response),
    )


def sync_detailed(
    *,
    client: AuthenticatedClient,
    body: RepairRequest,
    keep: bool | Unset = False,

) -> Response[HTTPValidationError | Problem | Problem | RepairResponse]:
    """ Remove forbidden edges from a gain

     The paper's pseudo-inverse repair, or a certified convex one (docs/theory.md §5).

    Whether Problem 1 still holds after the repair is reported in
    `verification.converges` (with notes), not raised: the paper's method
    carries no guarantee.

    Args:
        keep (bool | Unset): Keep the answer and its request in the job store: the answer carries
            `Design-Id` and `Location: /v1/designs/{id}`, and /v1/simulate, /v1/repair and the studies
            take `design_id` instead of the request (docs/jobs.md). Default: False.
        body (RepairRequest): A gain, the eigenstructure it assigned, and the edges that must
            disappear.

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Response[HTTPValidationError | Problem | Problem | RepairResponse]
     """


    kwargs = _get_kwargs(
        body=body,
keep=keep,

    )

    response = client.get_httpx_client().request(
        **kwargs,
    )

    return _build_response(client=client, response=response)

def sync(
    *,
    client: AuthenticatedClient,
    body: RepairRequest,
    keep: bool | Unset = False,

) -> HTTPValidationError | Problem | Problem | RepairResponse | None:
    """ Remove forbidden edges from a gain

     The paper's pseudo-inverse repair, or a certified convex one (docs/theory.md §5).

    Whether Problem 1 still holds after the repair is reported in
    `verification.converges` (with notes), not raised: the paper's method
    carries no guarantee.

    Args:
        keep (bool | Unset): Keep the answer and its request in the job store: the answer carries
            `Design-Id` and `Location: /v1/designs/{id}`, and /v1/simulate, /v1/repair and the studies
            take `design_id` instead of the request (docs/jobs.md). Default: False.
        body (RepairRequest): A gain, the eigenstructure it assigned, and the edges that must
            disappear.

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        HTTPValidationError | Problem | Problem | RepairResponse
     """


    return sync_detailed(
        client=client,
body=body,
keep=keep,

    ).parsed

async def asyncio_detailed(
    *,
    client: AuthenticatedClient,
    body: RepairRequest,
    keep: bool | Unset = False,

) -> Response[HTTPValidationError | Problem | Problem | RepairResponse]:
    """ Remove forbidden edges from a gain

     The paper's pseudo-inverse repair, or a certified convex one (docs/theory.md §5).

    Whether Problem 1 still holds after the repair is reported in
    `verification.converges` (with notes), not raised: the paper's method
    carries no guarantee.

    Args:
        keep (bool | Unset): Keep the answer and its request in the job store: the answer carries
            `Design-Id` and `Location: /v1/designs/{id}`, and /v1/simulate, /v1/repair and the studies
            take `design_id` instead of the request (docs/jobs.md). Default: False.
        body (RepairRequest): A gain, the eigenstructure it assigned, and the edges that must
            disappear.

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Response[HTTPValidationError | Problem | Problem | RepairResponse]
     """


    kwargs = _get_kwargs(
        body=body,
keep=keep,

    )

    response = await client.get_async_httpx_client().request(
        **kwargs
    )

    return _build_response(client=client, response=response)

async def asyncio(
    *,
    client: AuthenticatedClient,
    body: RepairRequest,
    keep: bool | Unset = False,

) -> HTTPValidationError | Problem | Problem | RepairResponse | None:
    """ Remove forbidden edges from a gain

     The paper's pseudo-inverse repair, or a certified convex one (docs/theory.md §5).

    Whether Problem 1 still holds after the repair is reported in
    `verification.converges` (with notes), not raised: the paper's method
    carries no guarantee.

    Args:
        keep (bool | Unset): Keep the answer and its request in the job store: the answer carries
            `Design-Id` and `Location: /v1/designs/{id}`, and /v1/simulate, /v1/repair and the studies
            take `design_id` instead of the request (docs/jobs.md). Default: False.
        body (RepairRequest): A gain, the eigenstructure it assigned, and the edges that must
            disappear.

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        HTTPValidationError | Problem | Problem | RepairResponse
     """


    return (await asyncio_detailed(
        client=client,
body=body,
keep=keep,

    )).parsed
