//! THE table of FMI 3.0 functions: one row per function of `fmi3Functions.h`,
//! with its C signature and what it forwards to in [`super::api`]; rows on an
//! instance also name their [`Function`](super::Function) and the mask of states
//! in which the standard allows the call. The same shape as the FMI 2 table
//! (`fmi2/functions.rs`), expanded by the same kinds of emitter:
//! - `fmi3/states.rs`: the [`Function`](super::Function) enum and the
//!   calling-sequence table;
//! - [`export_fmi3!`](crate::export_fmi3): the `extern "C"` symbols of an FMU;
//! - crate `fmi-importer`: the importer's function-pointer table.
//!
//! Every FMI 3.0 function has a row. Those of capabilities this layer does not
//! offer (scheduled execution, event mode in co-simulation, configuration
//! mode, clocks, adjoint derivatives, variable dependencies, output
//! derivatives, types without variables) answer fmi3Error with a log message
//! saying so; the model-exchange rows answer so on a co-simulation instance.

/// The FMI 3.0 function table (see the module documentation); invoke as
/// `fmi3_function_table!(emitter)` or `fmi3_function_table!(emitter, extra tokens)`.
#[macro_export]
macro_rules! fmi3_function_table {
    ($emit:ident $(, $extra:tt)*) => {
        $emit! {
            [$($extra)*]
            without_instance {
                fn fmi3GetVersion() -> *const c_char => version();
                fn fmi3InstantiateModelExchange(
                    instanceName: fmi3String,
                    instantiationToken: fmi3String,
                    resourcePath: fmi3String,
                    visible: fmi3Boolean,
                    loggingOn: fmi3Boolean,
                    instanceEnvironment: fmi3InstanceEnvironment,
                    logMessage: Option<fmi3LogMessageCallback>
                ) -> fmi3Instance
                    => instantiate_model_exchange(instanceName, instantiationToken, resourcePath, visible,
                        loggingOn, instanceEnvironment, logMessage);
                fn fmi3InstantiateCoSimulation(
                    instanceName: fmi3String,
                    instantiationToken: fmi3String,
                    resourcePath: fmi3String,
                    visible: fmi3Boolean,
                    loggingOn: fmi3Boolean,
                    eventModeUsed: fmi3Boolean,
                    earlyReturnAllowed: fmi3Boolean,
                    requiredIntermediateVariables: *const fmi3ValueReference,
                    nRequiredIntermediateVariables: usize,
                    instanceEnvironment: fmi3InstanceEnvironment,
                    logMessage: Option<fmi3LogMessageCallback>,
                    intermediateUpdate: Option<fmi3IntermediateUpdateCallback>
                ) -> fmi3Instance
                    => instantiate_co_simulation(instanceName, instantiationToken, resourcePath, visible,
                        loggingOn, eventModeUsed, earlyReturnAllowed, requiredIntermediateVariables,
                        nRequiredIntermediateVariables, instanceEnvironment, logMessage, intermediateUpdate);
                fn fmi3InstantiateScheduledExecution(
                    instanceName: fmi3String,
                    _instantiationToken: fmi3String,
                    _resourcePath: fmi3String,
                    _visible: fmi3Boolean,
                    loggingOn: fmi3Boolean,
                    instanceEnvironment: fmi3InstanceEnvironment,
                    logMessage: Option<fmi3LogMessageCallback>,
                    _clockUpdate: Option<fmi3ClockUpdateCallback>,
                    _lockPreemption: Option<fmi3LockPreemptionCallback>,
                    _unlockPreemption: Option<fmi3UnlockPreemptionCallback>
                ) -> fmi3Instance
                    => refuse_instantiation(instanceName, loggingOn, instanceEnvironment, logMessage,
                        "fmi3InstantiateScheduledExecution", "scheduled execution; this FMU offers co-simulation and model exchange only");
            }
            with_instance {
                SetDebugLogging [ALIVE]
                fn fmi3SetDebugLogging(
                    instance: fmi3Instance,
                    loggingOn: fmi3Boolean,
                    nCategories: usize,
                    categories: *const fmi3String
                ) -> fmi3Status => set_debug_logging(instance, loggingOn, nCategories, categories);
                // Also when fatal: the memory is Rust's and can always be released.
                FreeInstance [SETTLED.or(Fatal.bit())]
                fn fmi3FreeInstance(instance: fmi3Instance) -> () => free_instance(instance);

                EnterInitializationMode [Instantiated.bit()]
                fn fmi3EnterInitializationMode(
                    instance: fmi3Instance,
                    toleranceDefined: fmi3Boolean,
                    tolerance: fmi3Float64,
                    startTime: fmi3Float64,
                    stopTimeDefined: fmi3Boolean,
                    stopTime: fmi3Float64
                ) -> fmi3Status
                    => enter_initialization_mode(instance, toleranceDefined, tolerance, startTime, stopTimeDefined, stopTime);
                ExitInitializationMode [InitializationMode.bit()]
                fn fmi3ExitInitializationMode(instance: fmi3Instance) -> fmi3Status
                    => exit_initialization_mode(instance);
                // Model exchange only: a co-simulation instance (instantiated with
                // eventModeUsed = false, the only choice) answers "not supported".
                EnterEventMode [ME_RUNNING]
                fn fmi3EnterEventMode(instance: fmi3Instance) -> fmi3Status => enter_event_mode(instance);
                Terminate [TERMINABLE]
                fn fmi3Terminate(instance: fmi3Instance) -> fmi3Status => terminate(instance);
                Reset [SETTLED]
                fn fmi3Reset(instance: fmi3Instance) -> fmi3Status => reset(instance);

                GetFloat32 [READABLE]
                fn fmi3GetFloat32(instance: fmi3Instance, valueReferences: *const fmi3ValueReference, nValueReferences: usize,
                    _values: *mut fmi3Float32, _nValues: usize) -> fmi3Status
                    => no_variables_of_type(instance, valueReferences, nValueReferences, "Float32");
                GetFloat64 [READABLE]
                fn fmi3GetFloat64(instance: fmi3Instance, valueReferences: *const fmi3ValueReference, nValueReferences: usize,
                    values: *mut fmi3Float64, nValues: usize) -> fmi3Status
                    => get_float64(instance, valueReferences, nValueReferences, values, nValues);
                GetInt8 [READABLE]
                fn fmi3GetInt8(instance: fmi3Instance, valueReferences: *const fmi3ValueReference, nValueReferences: usize,
                    _values: *mut fmi3Int8, _nValues: usize) -> fmi3Status
                    => no_variables_of_type(instance, valueReferences, nValueReferences, "Int8");
                GetUInt8 [READABLE]
                fn fmi3GetUInt8(instance: fmi3Instance, valueReferences: *const fmi3ValueReference, nValueReferences: usize,
                    _values: *mut fmi3UInt8, _nValues: usize) -> fmi3Status
                    => no_variables_of_type(instance, valueReferences, nValueReferences, "UInt8");
                GetInt16 [READABLE]
                fn fmi3GetInt16(instance: fmi3Instance, valueReferences: *const fmi3ValueReference, nValueReferences: usize,
                    _values: *mut fmi3Int16, _nValues: usize) -> fmi3Status
                    => no_variables_of_type(instance, valueReferences, nValueReferences, "Int16");
                GetUInt16 [READABLE]
                fn fmi3GetUInt16(instance: fmi3Instance, valueReferences: *const fmi3ValueReference, nValueReferences: usize,
                    _values: *mut fmi3UInt16, _nValues: usize) -> fmi3Status
                    => no_variables_of_type(instance, valueReferences, nValueReferences, "UInt16");
                GetInt32 [READABLE]
                fn fmi3GetInt32(instance: fmi3Instance, valueReferences: *const fmi3ValueReference, nValueReferences: usize,
                    values: *mut fmi3Int32, nValues: usize) -> fmi3Status
                    => get_int32(instance, valueReferences, nValueReferences, values, nValues);
                GetUInt32 [READABLE]
                fn fmi3GetUInt32(instance: fmi3Instance, valueReferences: *const fmi3ValueReference, nValueReferences: usize,
                    _values: *mut fmi3UInt32, _nValues: usize) -> fmi3Status
                    => no_variables_of_type(instance, valueReferences, nValueReferences, "UInt32");
                GetInt64 [READABLE]
                fn fmi3GetInt64(instance: fmi3Instance, valueReferences: *const fmi3ValueReference, nValueReferences: usize,
                    _values: *mut fmi3Int64, _nValues: usize) -> fmi3Status
                    => no_variables_of_type(instance, valueReferences, nValueReferences, "Int64");
                GetUInt64 [READABLE]
                fn fmi3GetUInt64(instance: fmi3Instance, valueReferences: *const fmi3ValueReference, nValueReferences: usize,
                    _values: *mut fmi3UInt64, _nValues: usize) -> fmi3Status
                    => no_variables_of_type(instance, valueReferences, nValueReferences, "UInt64");
                GetBoolean [READABLE]
                fn fmi3GetBoolean(instance: fmi3Instance, valueReferences: *const fmi3ValueReference, nValueReferences: usize,
                    values: *mut fmi3Boolean, nValues: usize) -> fmi3Status
                    => get_boolean(instance, valueReferences, nValueReferences, values, nValues);
                GetString [READABLE]
                fn fmi3GetString(instance: fmi3Instance, valueReferences: *const fmi3ValueReference, nValueReferences: usize,
                    values: *mut fmi3String, nValues: usize) -> fmi3Status
                    => get_string(instance, valueReferences, nValueReferences, values, nValues);
                GetBinary [READABLE]
                fn fmi3GetBinary(instance: fmi3Instance, valueReferences: *const fmi3ValueReference, nValueReferences: usize,
                    _valueSizes: *mut usize, _values: *mut fmi3Binary, _nValues: usize) -> fmi3Status
                    => no_variables_of_type(instance, valueReferences, nValueReferences, "Binary");
                GetClock [READABLE]
                fn fmi3GetClock(instance: fmi3Instance, valueReferences: *const fmi3ValueReference, nValueReferences: usize,
                    _values: *mut fmi3Clock) -> fmi3Status
                    => no_variables_of_type(instance, valueReferences, nValueReferences, "Clock");

                SetFloat32 [WRITABLE]
                fn fmi3SetFloat32(instance: fmi3Instance, valueReferences: *const fmi3ValueReference, nValueReferences: usize,
                    _values: *const fmi3Float32, _nValues: usize) -> fmi3Status
                    => no_variables_of_type(instance, valueReferences, nValueReferences, "Float32");
                SetFloat64 [WRITABLE]
                fn fmi3SetFloat64(instance: fmi3Instance, valueReferences: *const fmi3ValueReference, nValueReferences: usize,
                    values: *const fmi3Float64, nValues: usize) -> fmi3Status
                    => set_float64(instance, valueReferences, nValueReferences, values, nValues);
                SetInt8 [WRITABLE]
                fn fmi3SetInt8(instance: fmi3Instance, valueReferences: *const fmi3ValueReference, nValueReferences: usize,
                    _values: *const fmi3Int8, _nValues: usize) -> fmi3Status
                    => no_variables_of_type(instance, valueReferences, nValueReferences, "Int8");
                SetUInt8 [WRITABLE]
                fn fmi3SetUInt8(instance: fmi3Instance, valueReferences: *const fmi3ValueReference, nValueReferences: usize,
                    _values: *const fmi3UInt8, _nValues: usize) -> fmi3Status
                    => no_variables_of_type(instance, valueReferences, nValueReferences, "UInt8");
                SetInt16 [WRITABLE]
                fn fmi3SetInt16(instance: fmi3Instance, valueReferences: *const fmi3ValueReference, nValueReferences: usize,
                    _values: *const fmi3Int16, _nValues: usize) -> fmi3Status
                    => no_variables_of_type(instance, valueReferences, nValueReferences, "Int16");
                SetUInt16 [WRITABLE]
                fn fmi3SetUInt16(instance: fmi3Instance, valueReferences: *const fmi3ValueReference, nValueReferences: usize,
                    _values: *const fmi3UInt16, _nValues: usize) -> fmi3Status
                    => no_variables_of_type(instance, valueReferences, nValueReferences, "UInt16");
                SetInt32 [WRITABLE]
                fn fmi3SetInt32(instance: fmi3Instance, valueReferences: *const fmi3ValueReference, nValueReferences: usize,
                    values: *const fmi3Int32, nValues: usize) -> fmi3Status
                    => set_int32(instance, valueReferences, nValueReferences, values, nValues);
                SetUInt32 [WRITABLE]
                fn fmi3SetUInt32(instance: fmi3Instance, valueReferences: *const fmi3ValueReference, nValueReferences: usize,
                    _values: *const fmi3UInt32, _nValues: usize) -> fmi3Status
                    => no_variables_of_type(instance, valueReferences, nValueReferences, "UInt32");
                SetInt64 [WRITABLE]
                fn fmi3SetInt64(instance: fmi3Instance, valueReferences: *const fmi3ValueReference, nValueReferences: usize,
                    _values: *const fmi3Int64, _nValues: usize) -> fmi3Status
                    => no_variables_of_type(instance, valueReferences, nValueReferences, "Int64");
                SetUInt64 [WRITABLE]
                fn fmi3SetUInt64(instance: fmi3Instance, valueReferences: *const fmi3ValueReference, nValueReferences: usize,
                    _values: *const fmi3UInt64, _nValues: usize) -> fmi3Status
                    => no_variables_of_type(instance, valueReferences, nValueReferences, "UInt64");
                SetBoolean [WRITABLE]
                fn fmi3SetBoolean(instance: fmi3Instance, valueReferences: *const fmi3ValueReference, nValueReferences: usize,
                    values: *const fmi3Boolean, nValues: usize) -> fmi3Status
                    => set_boolean(instance, valueReferences, nValueReferences, values, nValues);
                SetString [WRITABLE]
                fn fmi3SetString(instance: fmi3Instance, valueReferences: *const fmi3ValueReference, nValueReferences: usize,
                    values: *const fmi3String, nValues: usize) -> fmi3Status
                    => set_string(instance, valueReferences, nValueReferences, values, nValues);
                SetBinary [WRITABLE]
                fn fmi3SetBinary(instance: fmi3Instance, valueReferences: *const fmi3ValueReference, nValueReferences: usize,
                    _valueSizes: *const usize, _values: *const fmi3Binary, _nValues: usize) -> fmi3Status
                    => no_variables_of_type(instance, valueReferences, nValueReferences, "Binary");
                SetClock [WRITABLE]
                fn fmi3SetClock(instance: fmi3Instance, valueReferences: *const fmi3ValueReference, nValueReferences: usize,
                    _values: *const fmi3Clock) -> fmi3Status
                    => no_variables_of_type(instance, valueReferences, nValueReferences, "Clock");

                GetNumberOfVariableDependencies [UNSUPPORTED]
                fn fmi3GetNumberOfVariableDependencies(instance: fmi3Instance, _valueReference: fmi3ValueReference,
                    _nDependencies: *mut usize) -> fmi3Status
                    => unsupported(instance, "variable dependencies (providesPerElementDependencies is false)");
                GetVariableDependencies [UNSUPPORTED]
                fn fmi3GetVariableDependencies(instance: fmi3Instance, _dependent: fmi3ValueReference,
                    _elementIndicesOfDependent: *mut usize, _independents: *mut fmi3ValueReference,
                    _elementIndicesOfIndependents: *mut usize, _dependencyKinds: *mut fmi3DependencyKind,
                    _nDependencies: usize) -> fmi3Status
                    => unsupported(instance, "variable dependencies (providesPerElementDependencies is false)");

                GetFMUState [SETTLED]
                fn fmi3GetFMUState(instance: fmi3Instance, FMUState: *mut fmi3FMUState) -> fmi3Status
                    => get_fmu_state(instance, FMUState);
                SetFMUState [SETTLED]
                fn fmi3SetFMUState(instance: fmi3Instance, FMUState: fmi3FMUState) -> fmi3Status
                    => set_fmu_state(instance, FMUState);
                FreeFMUState [SETTLED]
                fn fmi3FreeFMUState(instance: fmi3Instance, FMUState: *mut fmi3FMUState) -> fmi3Status
                    => free_fmu_state(instance, FMUState);
                SerializedFMUStateSize [SETTLED]
                fn fmi3SerializedFMUStateSize(instance: fmi3Instance, FMUState: fmi3FMUState, size: *mut usize)
                    -> fmi3Status => serialized_fmu_state_size(instance, FMUState, size);
                SerializeFMUState [SETTLED]
                fn fmi3SerializeFMUState(instance: fmi3Instance, FMUState: fmi3FMUState,
                    serializedState: *mut fmi3Byte, size: usize) -> fmi3Status
                    => serialize_fmu_state(instance, FMUState, serializedState, size);
                DeserializeFMUState [SETTLED]
                fn fmi3DeserializeFMUState(instance: fmi3Instance, serializedState: *const fmi3Byte, size: usize,
                    FMUState: *mut fmi3FMUState) -> fmi3Status
                    => deserialize_fmu_state(instance, serializedState, size, FMUState);

                GetDirectionalDerivative [READABLE]
                fn fmi3GetDirectionalDerivative(instance: fmi3Instance,
                    unknowns: *const fmi3ValueReference, nUnknowns: usize,
                    knowns: *const fmi3ValueReference, nKnowns: usize,
                    seed: *const fmi3Float64, nSeed: usize,
                    sensitivity: *mut fmi3Float64, nSensitivity: usize) -> fmi3Status
                    => get_directional_derivative(instance, unknowns, nUnknowns, knowns, nKnowns, seed, nSeed, sensitivity, nSensitivity);
                GetAdjointDerivative [UNSUPPORTED]
                fn fmi3GetAdjointDerivative(instance: fmi3Instance,
                    _unknowns: *const fmi3ValueReference, _nUnknowns: usize,
                    _knowns: *const fmi3ValueReference, _nKnowns: usize,
                    _seed: *const fmi3Float64, _nSeed: usize,
                    _sensitivity: *mut fmi3Float64, _nSensitivity: usize) -> fmi3Status
                    => unsupported(instance, "adjoint derivatives (providesAdjointDerivatives is false)");

                EnterConfigurationMode [UNSUPPORTED]
                fn fmi3EnterConfigurationMode(instance: fmi3Instance) -> fmi3Status
                    => unsupported(instance, "configuration mode; this FMU has no structural parameters");
                ExitConfigurationMode [UNSUPPORTED]
                fn fmi3ExitConfigurationMode(instance: fmi3Instance) -> fmi3Status
                    => unsupported(instance, "configuration mode; this FMU has no structural parameters");

                GetIntervalDecimal [UNSUPPORTED]
                fn fmi3GetIntervalDecimal(instance: fmi3Instance, _valueReferences: *const fmi3ValueReference,
                    _nValueReferences: usize, _intervals: *mut fmi3Float64, _qualifiers: *mut fmi3IntervalQualifier)
                    -> fmi3Status => unsupported(instance, "clocks; this FMU has none");
                GetIntervalFraction [UNSUPPORTED]
                fn fmi3GetIntervalFraction(instance: fmi3Instance, _valueReferences: *const fmi3ValueReference,
                    _nValueReferences: usize, _counters: *mut fmi3UInt64, _resolutions: *mut fmi3UInt64,
                    _qualifiers: *mut fmi3IntervalQualifier) -> fmi3Status
                    => unsupported(instance, "clocks; this FMU has none");
                GetShiftDecimal [UNSUPPORTED]
                fn fmi3GetShiftDecimal(instance: fmi3Instance, _valueReferences: *const fmi3ValueReference,
                    _nValueReferences: usize, _shifts: *mut fmi3Float64) -> fmi3Status
                    => unsupported(instance, "clocks; this FMU has none");
                GetShiftFraction [UNSUPPORTED]
                fn fmi3GetShiftFraction(instance: fmi3Instance, _valueReferences: *const fmi3ValueReference,
                    _nValueReferences: usize, _counters: *mut fmi3UInt64, _resolutions: *mut fmi3UInt64) -> fmi3Status
                    => unsupported(instance, "clocks; this FMU has none");
                SetIntervalDecimal [UNSUPPORTED]
                fn fmi3SetIntervalDecimal(instance: fmi3Instance, _valueReferences: *const fmi3ValueReference,
                    _nValueReferences: usize, _intervals: *const fmi3Float64) -> fmi3Status
                    => unsupported(instance, "clocks; this FMU has none");
                SetIntervalFraction [UNSUPPORTED]
                fn fmi3SetIntervalFraction(instance: fmi3Instance, _valueReferences: *const fmi3ValueReference,
                    _nValueReferences: usize, _counters: *const fmi3UInt64, _resolutions: *const fmi3UInt64)
                    -> fmi3Status => unsupported(instance, "clocks; this FMU has none");
                SetShiftDecimal [UNSUPPORTED]
                fn fmi3SetShiftDecimal(instance: fmi3Instance, _valueReferences: *const fmi3ValueReference,
                    _nValueReferences: usize, _shifts: *const fmi3Float64) -> fmi3Status
                    => unsupported(instance, "clocks; this FMU has none");
                SetShiftFraction [UNSUPPORTED]
                fn fmi3SetShiftFraction(instance: fmi3Instance, _valueReferences: *const fmi3ValueReference,
                    _nValueReferences: usize, _counters: *const fmi3UInt64, _resolutions: *const fmi3UInt64)
                    -> fmi3Status => unsupported(instance, "clocks; this FMU has none");
                EvaluateDiscreteStates [UNSUPPORTED]
                fn fmi3EvaluateDiscreteStates(instance: fmi3Instance) -> fmi3Status
                    => unsupported(instance, "providesEvaluateDiscreteStates is false");
                UpdateDiscreteStates [EventMode.bit()]
                fn fmi3UpdateDiscreteStates(instance: fmi3Instance,
                    discreteStatesNeedUpdate: *mut fmi3Boolean, terminateSimulation: *mut fmi3Boolean,
                    nominalsOfContinuousStatesChanged: *mut fmi3Boolean,
                    valuesOfContinuousStatesChanged: *mut fmi3Boolean,
                    nextEventTimeDefined: *mut fmi3Boolean, nextEventTime: *mut fmi3Float64) -> fmi3Status
                    => update_discrete_states(instance, discreteStatesNeedUpdate, terminateSimulation,
                        nominalsOfContinuousStatesChanged, valuesOfContinuousStatesChanged,
                        nextEventTimeDefined, nextEventTime);

                // Model exchange (a co-simulation instance answers "not supported").
                EnterContinuousTimeMode [EventMode.bit()]
                fn fmi3EnterContinuousTimeMode(instance: fmi3Instance) -> fmi3Status
                    => enter_continuous_time_mode(instance);
                CompletedIntegratorStep [ContinuousTimeMode.bit()]
                fn fmi3CompletedIntegratorStep(instance: fmi3Instance, noSetFMUStatePriorToCurrentPoint: fmi3Boolean,
                    enterEventMode: *mut fmi3Boolean, terminateSimulation: *mut fmi3Boolean) -> fmi3Status
                    => completed_integrator_step(instance, noSetFMUStatePriorToCurrentPoint, enterEventMode,
                        terminateSimulation);
                SetTime [ME_RUNNING]
                fn fmi3SetTime(instance: fmi3Instance, time: fmi3Float64) -> fmi3Status => set_time(instance, time);
                SetContinuousStates [ContinuousTimeMode.bit()]
                fn fmi3SetContinuousStates(instance: fmi3Instance, continuousStates: *const fmi3Float64,
                    nContinuousStates: usize) -> fmi3Status
                    => set_continuous_states(instance, continuousStates, nContinuousStates);
                GetContinuousStateDerivatives [ME_READABLE]
                fn fmi3GetContinuousStateDerivatives(instance: fmi3Instance, derivatives: *mut fmi3Float64,
                    nContinuousStates: usize) -> fmi3Status
                    => get_derivatives(instance, derivatives, nContinuousStates);
                GetEventIndicators [ME_READABLE]
                fn fmi3GetEventIndicators(instance: fmi3Instance, eventIndicators: *mut fmi3Float64,
                    nEventIndicators: usize) -> fmi3Status
                    => get_event_indicators(instance, eventIndicators, nEventIndicators);
                GetContinuousStates [ME_READABLE]
                fn fmi3GetContinuousStates(instance: fmi3Instance, continuousStates: *mut fmi3Float64,
                    nContinuousStates: usize) -> fmi3Status
                    => get_continuous_states(instance, continuousStates, nContinuousStates);
                GetNominalsOfContinuousStates [ME_READABLE]
                fn fmi3GetNominalsOfContinuousStates(instance: fmi3Instance, nominals: *mut fmi3Float64,
                    nContinuousStates: usize) -> fmi3Status
                    => get_nominals_of_continuous_states(instance, nominals, nContinuousStates);
                GetNumberOfEventIndicators [ME_COUNT]
                fn fmi3GetNumberOfEventIndicators(instance: fmi3Instance, nEventIndicators: *mut usize)
                    -> fmi3Status => get_number_of_event_indicators(instance, nEventIndicators);
                GetNumberOfContinuousStates [ME_COUNT]
                fn fmi3GetNumberOfContinuousStates(instance: fmi3Instance, nContinuousStates: *mut usize)
                    -> fmi3Status => get_number_of_continuous_states(instance, nContinuousStates);

                // Co-simulation.
                EnterStepMode [UNSUPPORTED]
                fn fmi3EnterStepMode(instance: fmi3Instance) -> fmi3Status
                    => unsupported(instance, "event mode (fmi3EnterStepMode leaves it); this FMU enters step mode from initialisation");
                GetOutputDerivatives [mask(&[StepComplete, StepFailed, Terminated, Error])]
                fn fmi3GetOutputDerivatives(instance: fmi3Instance, _valueReferences: *const fmi3ValueReference,
                    _nValueReferences: usize, _orders: *const fmi3Int32, _values: *mut fmi3Float64, _nValues: usize)
                    -> fmi3Status => unsupported(instance, "output derivatives (maxOutputDerivativeOrder is 0)");
                DoStep [StepComplete.bit()]
                fn fmi3DoStep(
                    instance: fmi3Instance,
                    currentCommunicationPoint: fmi3Float64,
                    communicationStepSize: fmi3Float64,
                    noSetFMUStatePriorToCurrentPoint: fmi3Boolean,
                    eventHandlingNeeded: *mut fmi3Boolean,
                    terminateSimulation: *mut fmi3Boolean,
                    earlyReturn: *mut fmi3Boolean,
                    lastSuccessfulTime: *mut fmi3Float64
                ) -> fmi3Status
                    => do_step(instance, currentCommunicationPoint, communicationStepSize, noSetFMUStatePriorToCurrentPoint,
                        eventHandlingNeeded, terminateSimulation, earlyReturn, lastSuccessfulTime);

                // Scheduled execution: never instantiated by this front end.
                ActivateModelPartition [UNSUPPORTED]
                fn fmi3ActivateModelPartition(instance: fmi3Instance, _clockReference: fmi3ValueReference,
                    _activationTime: fmi3Float64) -> fmi3Status
                    => unsupported(instance, "scheduled execution; this FMU offers co-simulation and model exchange only");
            }
        }
    };
}
