from http import HTTPStatus
from typing import Any, cast
from urllib.parse import quote

import httpx

from ...client import AuthenticatedClient, Client
from ...types import Response, UNSET
from ... import errors

from ...models.http_validation_error import HTTPValidationError
from ...models.problem import Problem
from ...models.simulate_request import SimulateRequest
from ...models.simulate_response import SimulateResponse
from ...types import UNSET, Unset
from typing import cast



def _get_kwargs(
    *,
    body: SimulateRequest,
    keep: bool | Unset = False,

) -> dict[str, Any]:
    headers: dict[str, Any] = {}


    

    params: dict[str, Any] = {}

    params["keep"] = keep


    params = {k: v for k, v in params.items() if v is not UNSET and v is not None}


    _kwargs: dict[str, Any] = {
        "method": "post",
        "url": "/v1/simulate",
        "params": params,
    }

    _kwargs["json"] = body.to_dict()

    headers["Content-Type"] = "application/json"

    _kwargs["headers"] = headers
    return _kwargs



def _parse_response(*, client: AuthenticatedClient | Client, response: httpx.Response) -> HTTPValidationError | Problem | Problem | SimulateResponse | None:
    if response.status_code == 200:
        response_200 = SimulateResponse.from_dict(response.json())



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


def _build_response(*, client: AuthenticatedClient | Client, response: httpx.Response) -> Response[HTTPValidationError | Problem | Problem | SimulateResponse]:
    return Response(
        status_code=HTTPStatus(response.status_code),
        content=response.content,
        headers=response.headers,
        parsed=_parse_response(client=client, response=response),
    )


def sync_detailed(
    *,
    client: AuthenticatedClient,
    body: SimulateRequest,
    keep: bool | Unset = False,

) -> Response[HTTPValidationError | Problem | Problem | SimulateResponse]:
    """ Simulate a design

     Exact trajectories for linear designs, an ODE for the rigid formation (docs/theory.md §9).

    Args:
        keep (bool | Unset): Keep the answer and its request in the job store: the answer carries
            `Design-Id` and `Location: /v1/designs/{id}`, and /v1/simulate, /v1/repair and the studies
            take `design_id` instead of the request (docs/jobs.md). Default: False.
        body (SimulateRequest): A design (given by the request that makes it), an initial state
            and a time grid.

            Simulation uses what the designer knows about the design — its
            eigenstructure or closed form — so the design is recomputed from its
            request rather than taken as a bare gain (a design is cheap next to a
            trustworthy trajectory of a non-normal closed loop).

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Response[HTTPValidationError | Problem | Problem | SimulateResponse]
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
    body: SimulateRequest,
    keep: bool | Unset = False,

) -> HTTPValidationError | Problem | Problem | SimulateResponse | None:
    """ Simulate a design

     Exact trajectories for linear designs, an ODE for the rigid formation (docs/theory.md §9).

    Args:
        keep (bool | Unset): Keep the answer and its request in the job store: the answer carries
            `Design-Id` and `Location: /v1/designs/{id}`, and /v1/simulate, /v1/repair and the studies
            take `design_id` instead of the request (docs/jobs.md). Default: False.
        body (SimulateRequest): A design (given by the request that makes it), an initial state
            and a time grid.

            Simulation uses what the designer knows about the design — its
            eigenstructure or closed form — so the design is recomputed from its
            request rather than taken as a bare gain (a design is cheap next to a
            trustworthy trajectory of a non-normal closed loop).

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        HTTPValidationError | Problem | Problem | SimulateResponse
     """


    return sync_detailed(
        client=client,
body=body,
keep=keep,

    ).parsed

async def asyncio_detailed(
    *,
    client: AuthenticatedClient,
    body: SimulateRequest,
    keep: bool | Unset = False,

) -> Response[HTTPValidationError | Problem | Problem | SimulateResponse]:
    """ Simulate a design

     Exact trajectories for linear designs, an ODE for the rigid formation (docs/theory.md §9).

    Args:
        keep (bool | Unset): Keep the answer and its request in the job store: the answer carries
            `Design-Id` and `Location: /v1/designs/{id}`, and /v1/simulate, /v1/repair and the studies
            take `design_id` instead of the request (docs/jobs.md). Default: False.
        body (SimulateRequest): A design (given by the request that makes it), an initial state
            and a time grid.

            Simulation uses what the designer knows about the design — its
            eigenstructure or closed form — so the design is recomputed from its
            request rather than taken as a bare gain (a design is cheap next to a
            trustworthy trajectory of a non-normal closed loop).

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Response[HTTPValidationError | Problem | Problem | SimulateResponse]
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
    body: SimulateRequest,
    keep: bool | Unset = False,

) -> HTTPValidationError | Problem | Problem | SimulateResponse | None:
    """ Simulate a design

     Exact trajectories for linear designs, an ODE for the rigid formation (docs/theory.md §9).

    Args:
        keep (bool | Unset): Keep the answer and its request in the job store: the answer carries
            `Design-Id` and `Location: /v1/designs/{id}`, and /v1/simulate, /v1/repair and the studies
            take `design_id` instead of the request (docs/jobs.md). Default: False.
        body (SimulateRequest): A design (given by the request that makes it), an initial state
            and a time grid.

            Simulation uses what the designer knows about the design — its
            eigenstructure or closed form — so the design is recomputed from its
            request rather than taken as a bare gain (a design is cheap next to a
            trustworthy trajectory of a non-normal closed loop).

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        HTTPValidationError | Problem | Problem | SimulateResponse
     """


    return (await asyncio_detailed(
        client=client,
body=body,
keep=keep,

    )).parsed
