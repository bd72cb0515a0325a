// RawEnvService: gymrpc.v1.EnvService with every method raw, so that the server receives each
// request as the bytes the client sent and parses it itself (request_bytes.h), and sends the
// bytes of its answers. gRPC's own parse would answer bytes it cannot read with INTERNAL,
// before any of gymrpc's code could say what is wrong with them.
#ifndef GYMRPC_SERVER_RAW_ENV_SERVICE_H_
#define GYMRPC_SERVER_RAW_ENV_SERVICE_H_

#include "gymrpc/v1/env_service.grpc.pb.h"

namespace gymrpc::server {

using RawEnvService = v1::EnvService::WithRawMethod_ListEnvs<
    v1::EnvService::WithRawMethod_Make<v1::EnvService::WithRawMethod_Reset<
        v1::EnvService::WithRawMethod_Step<v1::EnvService::WithRawMethod_Render<
            v1::EnvService::WithRawMethod_Close<v1::EnvService::WithRawMethod_GetTransitionModel<
                v1::EnvService::WithRawMethod_VectorReset<
                    v1::EnvService::WithRawMethod_VectorStep<v1::EnvService::WithRawMethod_Session<
                        v1::EnvService::WithRawMethod_Lease<v1::EnvService::Service>>>>>>>>>>>;

}  // namespace gymrpc::server

#endif  // GYMRPC_SERVER_RAW_ENV_SERVICE_H_
