from http import HTTPStatus
from typing import Any, cast
from urllib.parse import quote

import httpx

from ...client import AuthenticatedClient, Client
from ...types import Response, UNSET
from ... import errors

from ...models.http_validation_error import HTTPValidationError
from ...models.kept_design import KeptDesign
from ...models.problem import Problem
from typing import cast



def _get_kwargs(
    design_id: str,

) -> dict[str, Any]:
    

    

    

    _kwargs: dict[str, Any] = {
        "method": "get",
        "url": "/v1/designs/{design_id}".format(design_id=quote(str(design_id), safe=""),),
    }


    return _kwargs



def _parse_response(*, client: AuthenticatedClient | Client, response: httpx.Response) -> HTTPValidationError | KeptDesign | Problem | None:
    if response.status_code == 200:
        response_200 = KeptDesign.from_dict(response.json())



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

    if response.status_code == 422:
        response_422 = HTTPValidationError.from_dict(response.json())



        return response_422

    if client.raise_on_unexpected_status:
        raise errors.UnexpectedStatus(response.status_code, response.content)
    else:
        return None


def _build_response(*, client: AuthenticatedClient | Client, response: httpx.Response) -> Response[HTTPValidationError | KeptDesign | Problem]:
    return Response(
        status_code=HTTPStatus(response.status_code),
        content=response.content,
        headers=response.headers,
        parsed=_parse_response(client=client, response=response),
    )


def sync_detailed(
    design_id: str,
    *,
    client: AuthenticatedClient,

) -> Response[HTTPValidationError | KeptDesign | Problem]:
    """ A kept design

     The kept answer `design_id`, the endpoint that gave it and its request.

    Args:
        design_id (str):

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Response[HTTPValidationError | KeptDesign | Problem]
     """


    kwargs = _get_kwargs(
        design_id=design_id,

    )

    response = client.get_httpx_client().request(
        **kwargs,
    )

    return _build_response(client=client, response=response)

def sync(
    design_id: str,
    *,
    client: AuthenticatedClient,

) -> HTTPValidationError | KeptDesign | Problem | None:
    """ A kept design

     The kept answer `design_id`, the endpoint that gave it and its request.

    Args:
        design_id (str):

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        HTTPValidationError | KeptDesign | Problem
     """


    return sync_detailed(
        design_id=design_id,
client=client,

    ).parsed

async def asyncio_detailed(
    design_id: str,
    *,
    client: AuthenticatedClient,

) -> Response[HTTPValidationError | KeptDesign | Problem]:
    """ A kept design

     The kept answer `design_id`, the endpoint that gave it and its request.

    Args:
        design_id (str):

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Response[HTTPValidationError | KeptDesign | Problem]
     """


    kwargs = _get_kwargs(
        design_id=design_id,

    )

    response = await client.get_async_httpx_client().request(
        **kwargs
    )

    return _build_response(client=client, response=response)

async def asyncio(
    design_id: str,
    *,
    client: AuthenticatedClient,

) -> HTTPValidationError | KeptDesign | Problem | None:
    """ A kept design

     The kept answer `design_id`, the endpoint that gave it and its request.

    Args:
        design_id (str):

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        HTTPValidationError | KeptDesign | Problem
     """


    return (await asyncio_detailed(
        design_id=design_id,
client=client,

    )).parsed
